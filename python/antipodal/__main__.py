"""``python -m antipodal``: the command line tool."""

from .cli import main

raise SystemExit(main())
