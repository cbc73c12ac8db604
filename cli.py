"""Top-level shim so ``python cli.py ...`` works from a checkout."""
import sys

from flexnet.cli import main

if __name__ == "__main__":
    sys.exit(main())
