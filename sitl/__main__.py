"""`python -m sitl` is `octo`."""

from .cli import main

raise SystemExit(main())
