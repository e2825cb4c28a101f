"""`python -m sitl` is `octo`."""

from .cli.main import main

raise SystemExit(main())
