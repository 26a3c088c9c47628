"""python -m ikgen.cli: the same as the ikgen command."""
import sys

from ikgen.cli import main

sys.exit(main())
