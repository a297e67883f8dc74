"""``python -m bumpkit``: the same as the ``bumpkit`` command."""

import sys

from bumpkit.cli import main

sys.exit(main())
