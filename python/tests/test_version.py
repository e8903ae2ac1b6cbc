"""oba.__version__ is the version of the library the package is built on, the
one `oba --version` prints."""

import re
import subprocess

import oba


def test_version_is_that_of_the_command(oba_exe):
    out = subprocess.run([oba_exe, "--version"], capture_output=True, text=True, check=True).stdout
    match = re.fullmatch(r"oba (\S+) \(commit (\S+)\)\n", out)
    assert match, f"oba --version printed {out!r}"
    assert oba.__version__ == match.group(1)


def test_version_is_major_minor_patch():
    assert re.fullmatch(r"\d+\.\d+\.\d+", oba.__version__)
