"""``python -m ncopt.cli``: the ncopt command."""

import sys

from . import main

sys.exit(main())
