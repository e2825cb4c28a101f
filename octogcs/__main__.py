"""`python -m octogcs`."""

from .cli import main

raise SystemExit(main())
