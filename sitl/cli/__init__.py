"""The `octo` command line: one module per command family."""
