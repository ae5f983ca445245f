"""Fixtures of the smash package's tests.

The environment (set by the ctest capi_python) names the tools; without it
the tests look for them in the build tree of this checkout:
  SMASH_LIBRARY       libsmash.so (else found by the package itself)
  SMASH_SHC           the shc binary, to assemble examples/asm/*.sasm
  SMASH_PHONG_SPHERE  the C++ example phong_sphere, the reference render
"""

import os
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "python" / "src"))
sys.path.insert(0, str(ROOT / "python" / "examples"))


def _tool(env: str, relative: str):
    p = os.environ.get(env)
    if p:
        return p
    for build in sorted(ROOT.glob("build*")):
        if (build / relative).is_file():
            return str(build / relative)
    return None


@pytest.fixture(scope="session")
def artifacts(tmp_path_factory):
    """A folder holding phong.smb/json and julia.smb/json."""
    shc = _tool("SMASH_SHC", "shc/shc")
    if not shc:
        pytest.skip("no shc: set SMASH_SHC or build the shc target")
    d = tmp_path_factory.mktemp("artifacts")
    for name in ("phong", "julia"):
        subprocess.run([shc, "asm", str(ROOT / "examples" / "asm" / f"{name}.sasm"), "-o", str(d / f"{name}.smb")],
                       check=True, capture_output=True)
    return d


@pytest.fixture(scope="session")
def phong_sphere():
    exe = _tool("SMASH_PHONG_SPHERE", "examples/phong_sphere")
    if not exe:
        pytest.skip("no phong_sphere: set SMASH_PHONG_SPHERE or build the phong_sphere target")
    return exe
