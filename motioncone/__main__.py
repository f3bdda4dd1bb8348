"""``python -m motioncone``: the same as the ``motioncone`` command."""

import sys

from .cli import main

sys.exit(main())
