import os

# MoorPy calls breakpoint() on some errors; never stop a test run on it.
os.environ.setdefault("PYTHONBREAKPOINT", "0")
# potential-flow runs cache their BEM solves here, not in the user's cache folder
if "MOORFSI_HYDRO_CACHE" not in os.environ:
    import tempfile

    os.environ["MOORFSI_HYDRO_CACHE"] = tempfile.mkdtemp(prefix="moorfsi-test-hydro-cache-")
