"""``python -m quatspline.cli`` (the same as the ``quatspline`` console script)."""

import sys

from quatspline.cli import main

sys.exit(main())
