"""`python -m soccersim serve|replay|team`: see soccersim.cli."""

import sys

from .cli import main

sys.exit(main())
