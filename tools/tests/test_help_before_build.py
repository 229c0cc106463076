"""``--help`` before the build: every console script prints its usage with no LCM types built.

On a fresh checkout after ``tools/bootstrap`` the venv exists but the CMake build has not yet
generated the Python LCM types. explore_tools.lcmtypes loads them on first use, so importing a
tool and building its argument parser must not touch them. Each test runs in a subprocess with
``EXPLORE_TYPES_PYTHON`` pointing at an empty directory, as if nothing were built.
"""
from __future__ import annotations

import os
import re
import subprocess
import sys
from pathlib import Path
from typing import List

import pytest

TOOLS = Path(__file__).resolve().parents[1]
PYPROJECT = TOOLS / "pyproject.toml"


def _script_modules() -> List[str]:
    """The modules of the console scripts of tools/pyproject.toml's [project.scripts], each once."""
    try:
        import tomllib
    except ModuleNotFoundError:  # Python < 3.11: read the few lines by hand
        section = re.search(r"^\[project\.scripts\]\n(.*?)(?=^\[|\Z)", PYPROJECT.read_text(),
                            re.M | re.S)
        assert section, f"no [project.scripts] in {PYPROJECT}"
        targets = re.findall(r'^\s*[\w.-]+\s*=\s*"([^"]+)"', section.group(1), re.M)
    else:
        targets = list(tomllib.loads(PYPROJECT.read_text())["project"]["scripts"].values())
    modules = sorted({t.split(":")[0] for t in targets})
    assert modules, f"no console scripts in {PYPROJECT}"
    return modules


def _unbuilt_env(empty: Path) -> dict:
    """The environment of a checkout whose LCM types are not built (types dir: ``empty``)."""
    path = os.pathsep.join(p for p in (str(TOOLS), os.environ.get("PYTHONPATH", "")) if p)
    return dict(os.environ, EXPLORE_TYPES_PYTHON=str(empty), PYTHONPATH=path)


@pytest.mark.parametrize("module", _script_modules())
def test_help_works_before_the_types_are_built(module: str, tmp_path: Path) -> None:
    empty = tmp_path / "no-types"
    empty.mkdir()
    res = subprocess.run([sys.executable, "-m", module, "--help"], cwd=tmp_path,
                         env=_unbuilt_env(empty), capture_output=True, text=True, timeout=120)
    info = f"{module} --help:\nstdout:\n{res.stdout[-2000:]}\nstderr:\n{res.stderr[-3000:]}"
    assert res.returncode == 0, info
    assert "usage:" in res.stdout, info
    assert "Traceback" not in res.stderr, info


def test_first_use_of_the_types_says_they_are_not_built(tmp_path: Path) -> None:
    empty = tmp_path / "no-types"
    empty.mkdir()
    code = (
        "from explore_tools import lcmtypes\n"  # importing needs nothing built
        "try:\n"
        "    lcmtypes.explore\n"
        "except lcmtypes.LcmTypesNotBuilt as e:\n"
        "    print('NOT BUILT:', e)\n"
        "else:\n"
        "    raise SystemExit('lcmtypes.explore loaded from an empty types directory')\n")
    res = subprocess.run([sys.executable, "-c", code], cwd=tmp_path, env=_unbuilt_env(empty),
                         capture_output=True, text=True, timeout=60)
    info = f"stdout:\n{res.stdout}\nstderr:\n{res.stderr}"
    assert res.returncode == 0, info
    assert "NOT BUILT:" in res.stdout, info
    assert str(empty.resolve()) in res.stdout and "Build them first" in res.stdout, info
