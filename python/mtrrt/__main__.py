import sys

from mtrrt.cli import main

sys.exit(main())
