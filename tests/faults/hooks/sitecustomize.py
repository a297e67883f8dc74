"""Imported by every Python process started with this folder on PYTHONPATH (the fault
tests' subprocesses, and the pool workers those spawn): start the faults their
``BUMPKIT_FAULT_*`` variables describe (see bumpkit_faults)."""

import os

if any(name.startswith("BUMPKIT_FAULT_") for name in os.environ):
    import bumpkit_faults

    bumpkit_faults.install_from_environment()
