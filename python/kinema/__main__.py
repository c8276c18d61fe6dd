"""``python -m kinema pgo ...``: the same program as the ``kinema`` console script."""

import sys

from ._cli import main

sys.exit(main())
