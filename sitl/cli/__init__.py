"""The `octo` command line: one module per command family, their shared flags in `_args`."""

from .octo import main

__all__ = ["main"]
