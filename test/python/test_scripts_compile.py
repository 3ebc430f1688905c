"""Every Python script of the package compiles: the ROS-side scripts (bench, demo, bag writer)
run only in `make bench` / `make demo`, which CI does not run, so a syntax error there would go
unnoticed until a user hits it."""

import glob
import os
import py_compile

import pytest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPTS = sorted(glob.glob(os.path.join(ROOT, "scripts", "*.py")) +
                 glob.glob(os.path.join(ROOT, "test", "ros", "*.py")))


@pytest.mark.parametrize("path", SCRIPTS, ids=[os.path.relpath(p, ROOT) for p in SCRIPTS])
def test_compiles(path, tmp_path):
    py_compile.compile(path, cfile=str(tmp_path / "out.pyc"), doraise=True)


def test_scripts_were_found():
    assert any(p.endswith("bench_report.py") for p in SCRIPTS)
