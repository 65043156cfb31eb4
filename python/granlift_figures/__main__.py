"""``python3 -m granlift_figures DIR [--out FIGDIR] [--format png,pdf] ...``:
what ``granlift figures DIR`` runs (docs/figures.md)."""
import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
