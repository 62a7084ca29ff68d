"""`python -m clinic_app` is the same as the `clinic-app` command."""

from __future__ import annotations

import sys

from clinic_app.cli import main

if __name__ == "__main__":
    # A frozen build starts the GUI's processing child through this entry point.
    import multiprocessing

    multiprocessing.freeze_support()
    sys.exit(main())
