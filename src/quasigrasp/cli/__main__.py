"""``python -m quasigrasp.cli``: the command line (as ``python -m quasigrasp``)."""

import sys

from . import main

sys.exit(main())
