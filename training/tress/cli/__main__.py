"""`python -m tress.cli`: the `tress` command without the installed script."""
import sys

from tress.cli import main

sys.exit(main())
