import sys

from ikgen.cli import main

sys.exit(main())
