"""Build the C core on its own (no Python.h) and run its validation programs."""
import pathlib
import shutil
import subprocess

import pytest

CSRC = pathlib.Path(__file__).resolve().parent.parent / "csrc"


@pytest.mark.skipif(shutil.which("make") is None or shutil.which("cc") is None,
                    reason="needs make and a C compiler")
def test_c_validation_programs(tmp_path):
    if not (CSRC / "Makefile").exists():
        pytest.skip("csrc/ not available next to the tests (installed package only)")
    res = subprocess.run(["make", "-C", str(CSRC), "check", f"BUILD={tmp_path}"],
                         capture_output=True, text=True, timeout=300)
    out = res.stdout + res.stderr
    assert res.returncode == 0, out
    assert "t_ode validation successful" in out
    assert "t_wheelset validation successful" in out
    assert "t_profile validation successful" in out
    assert "t_yaw validation successful" in out
    # the core must compile without warnings under -Wall -Wextra -pedantic
    assert "warning:" not in out, out


def test_core_has_no_python():
    for f in CSRC.glob("*.[ch]"):
        assert "Python.h" not in f.read_text(), f"{f.name} includes Python.h"
