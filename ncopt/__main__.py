"""``python -m ncopt``: the ncopt command (:func:`ncopt.cli.main`)."""

import sys

from .cli import main

sys.exit(main())
