"""``python -m longtrack.cli``: the ``longtrack`` command."""

import sys

from longtrack.cli import main

sys.exit(main())
