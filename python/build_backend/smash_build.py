"""The PEP 517 build backend of the sh-smash package: setuptools' build_meta, plus the runtime.

A wheel of the package carries libsmash.so (in smash/_runtime/), so that `import smash` finds it with
no environment variable. The backend takes the library from, in order:

1. ``--config-settings smash-library=PATH``: a libsmash.so built or installed already
   (``build/libsmash/libsmash.so``, ``PREFIX/lib/libsmash.so``);
2. pkg-config's ``smash.pc`` (``cmake --install build --prefix PREFIX`` and
   ``PKG_CONFIG_PATH=PREFIX/lib/pkgconfig``), if its version is this package's;
3. else it builds the library with CMake from the source tree above this folder into a temporary
   folder outside the tree (``cmake --build TMP --target smash_c``: minutes; needs the Debian
   packages of README.md). ``--config-settings smash-build=no`` turns this off (an error instead).

Every hook works on a copy of the package in a temporary folder, so a build leaves nothing in the
tree (setuptools would write build/ and *.egg-info beside the sources). The version is the project's
VERSION file (one version number for the library, shc and this package). The wheel's tag is
py3-none-PLATFORM: the library is native code, the Python code is ctypes only.

Offline, with the system's setuptools and wheel:
    pip install --no-build-isolation --no-index ./python --config-settings smash-library=PATH
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import sysconfig
import tempfile
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Dict, Iterator, List, Optional

from setuptools import build_meta as _setuptools

PACKAGE_DIR = Path(__file__).resolve().parent.parent  # python/
SOURCE_ROOT = PACKAGE_DIR.parent  # the repository, when building from a checkout
# What the staged copy holds (build_backend/ too: an sdist builds its wheel with it).
_STAGED = ("pyproject.toml", "README.md", "src", "build_backend")

ConfigSettings = Optional[Dict[str, Any]]


class RuntimeNotFound(RuntimeError):
    pass


def _version() -> str:
    for candidate in (SOURCE_ROOT / "VERSION", PACKAGE_DIR / "VERSION"):  # a checkout, or an sdist
        if candidate.is_file():
            return candidate.read_text().strip()
    raise RuntimeNotFound(f"no VERSION file in {SOURCE_ROOT} or {PACKAGE_DIR}: build from the repository's python/")


def _setting(config_settings: ConfigSettings, name: str) -> Optional[str]:
    value = (config_settings or {}).get(name)
    if isinstance(value, list):  # given more than once: the last wins
        value = value[-1] if value else None
    return value


def _library_from_pkg_config(version: str) -> Optional[Path]:
    try:
        libdir = subprocess.run(["pkg-config", "--variable=libdir", "smash"], capture_output=True, text=True,
                                check=False, timeout=30)
        modversion = subprocess.run(["pkg-config", "--modversion", "smash"], capture_output=True, text=True,
                                    check=False, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    if libdir.returncode != 0 or not libdir.stdout.strip():
        return None
    if modversion.stdout.strip() != version:
        print(f"smash_build: pkg-config's smash is version {modversion.stdout.strip()}, this package {version}: "
              "not used", file=sys.stderr)
        return None
    lib = Path(libdir.stdout.strip()) / "libsmash.so"
    return lib if lib.exists() else None


def _library_from_cmake(work: Path) -> Path:
    if not (SOURCE_ROOT / "CMakeLists.txt").is_file():
        raise RuntimeNotFound("no libsmash.so: give --config-settings smash-library=PATH, or put a prefix's "
                              "lib/pkgconfig on PKG_CONFIG_PATH (this is not a source checkout to build it from)")
    build = work / "cmake-build"
    print(f"smash_build: building libsmash.so with CMake in {build} (minutes; --config-settings "
          "smash-library=PATH takes a built one)", file=sys.stderr)
    configure = ["cmake", "-S", str(SOURCE_ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                 "-DSH_BUILD_TESTS=OFF"]
    if shutil.which("ninja"):
        configure += ["-G", "Ninja"]
    for argv in (configure, ["cmake", "--build", str(build), "--target", "smash_c", "--parallel"]):
        subprocess.run(argv, check=True, stdout=sys.stderr)
    return build / "libsmash" / "libsmash.so"


def _find_runtime(config_settings: ConfigSettings, version: str, work: Path) -> Path:
    given = _setting(config_settings, "smash-library")
    if given:
        lib = Path(given).expanduser()
        if not lib.is_file():
            raise RuntimeNotFound(f"smash-library={given}: no such file; give the path of a built libsmash.so")
        return lib
    lib = _library_from_pkg_config(version)
    if lib is not None:
        return lib
    if (_setting(config_settings, "smash-build") or "").lower() in ("no", "off", "false", "0"):
        raise RuntimeNotFound("no libsmash.so given (smash-library=PATH) or found through pkg-config (smash.pc), "
                              "and smash-build=no forbids building one")
    return _library_from_cmake(work)


@contextmanager
def _staged(config_settings: ConfigSettings, with_runtime: bool) -> Iterator[Path]:
    """A copy of the package (with its VERSION, and the runtime when a wheel needs it), as the cwd."""
    version = _version()
    old_cwd = os.getcwd()
    with tempfile.TemporaryDirectory(prefix="sh-smash-build-") as tmp:
        work = Path(tmp)
        stage = work / "package"
        stage.mkdir()
        for name in _STAGED:
            source = PACKAGE_DIR / name
            if source.is_dir():
                shutil.copytree(source, stage / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc",
                                                                                    "*.egg-info", "_runtime"))
            else:
                shutil.copy2(source, stage / name)
        (stage / "VERSION").write_text(version + "\n")
        (stage / "MANIFEST.in").write_text("include VERSION\ngraft build_backend\nglobal-exclude *.py[co]\n")
        if with_runtime:
            lib = _find_runtime(config_settings, version, work).resolve()
            runtime = stage / "src" / "smash" / "_runtime"
            runtime.mkdir()
            shutil.copy2(lib, runtime / lib.name)
            # A platform wheel (native code inside), for any Python 3: py3-none-PLATFORM.
            platform = sysconfig.get_platform().replace("-", "_").replace(".", "_")
            (stage / "setup.cfg").write_text(f"[bdist_wheel]\nplat_name = {platform}\n")
        os.chdir(stage)
        try:
            yield stage
        finally:
            os.chdir(old_cwd)


def _no_settings(config_settings: ConfigSettings) -> ConfigSettings:
    """setuptools reads some keys of config_settings itself: pass only those, never ours."""
    return {k: v for k, v in (config_settings or {}).items() if not k.startswith("smash-")} or None


# ---- the PEP 517 hooks ------------------------------------------------------------------------------

def get_requires_for_build_wheel(config_settings: ConfigSettings = None) -> List[str]:
    with _staged(config_settings, with_runtime=False):
        return _setuptools.get_requires_for_build_wheel(_no_settings(config_settings))


def get_requires_for_build_sdist(config_settings: ConfigSettings = None) -> List[str]:
    with _staged(config_settings, with_runtime=False):
        return _setuptools.get_requires_for_build_sdist(_no_settings(config_settings))


def prepare_metadata_for_build_wheel(metadata_directory: str, config_settings: ConfigSettings = None) -> str:
    with _staged(config_settings, with_runtime=False):
        return _setuptools.prepare_metadata_for_build_wheel(os.path.abspath(metadata_directory),
                                                            _no_settings(config_settings))


def build_wheel(wheel_directory: str, config_settings: ConfigSettings = None,
                metadata_directory: Optional[str] = None) -> str:
    wheel_directory = os.path.abspath(wheel_directory)
    with _staged(config_settings, with_runtime=True):
        # (metadata_directory is not passed on: setuptools makes the same metadata again in the stage)
        return _setuptools.build_wheel(wheel_directory, _no_settings(config_settings))


def build_sdist(sdist_directory: str, config_settings: ConfigSettings = None) -> str:
    sdist_directory = os.path.abspath(sdist_directory)
    with _staged(config_settings, with_runtime=False):
        return _setuptools.build_sdist(sdist_directory, _no_settings(config_settings))
