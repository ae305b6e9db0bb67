"""``python -m hrc`` does what the ``hrc`` command does."""

import sys

from .orchestrator.cli import main

sys.exit(main())
