"""``python -m study STUDY.toml``: see ``study.cli``."""

import sys

from pycli import interrupts
from study.cli import main

sys.exit(interrupts.exit_status(main()))
