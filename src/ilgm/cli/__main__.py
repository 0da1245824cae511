"""`python -m ilgm.cli`: the `ilgm` command."""

import sys

from ilgm.cli import main

sys.exit(main())
