import sys

from mtrrt.entry import main

sys.exit(main())
