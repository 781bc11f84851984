import os

# MoorPy calls breakpoint() on some errors; never stop a test run on it.
os.environ.setdefault("PYTHONBREAKPOINT", "0")
