"""``python -m legval ...``: the same as the ``legval`` console script."""

import sys

from legval.cli import main

sys.exit(main())
