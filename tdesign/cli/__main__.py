"""``python3 -m tdesign.cli``: the ``tdesign`` command."""

import sys

from . import main

sys.exit(main())
