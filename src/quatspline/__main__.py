"""``python -m quatspline``: the ``quatspline`` command."""

import sys

from quatspline.cli import main

sys.exit(main())
