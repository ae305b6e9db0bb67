"""``python -m orchestrator`` does what ``hrc`` does."""

import sys

from .cli import main

sys.exit(main())
