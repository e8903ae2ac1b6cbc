"""Shared by the Python tests: where the bundled scenes and the oba command are.

CTest (python/CMakeLists.txt) sets PYTHONPATH to the build's package,
OBA_EXE to the command and OBA_SOURCE_DIR to the source tree.
"""

import os
import pathlib
import sys

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("OBA_SOURCE_DIR", pathlib.Path(__file__).resolve().parents[2]))
SCENES = SOURCE_DIR / "scenes"

# The documentation's pile generator (python/examples/random_piles.py), so
# that the tests run the example's own scenes.
sys.path.insert(0, str(SOURCE_DIR / "python" / "examples"))


@pytest.fixture
def oba_exe():
    exe = os.environ.get("OBA_EXE")
    if not exe:
        pytest.skip("OBA_EXE is not set (run the tests through ctest)")
    return exe
