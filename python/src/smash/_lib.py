"""Finding libsmash.so and declaring the functions of smash.h for ctypes."""

from __future__ import annotations

import ctypes
import ctypes.util
import os
import subprocess
import threading
from pathlib import Path
from typing import Optional

c_float_p = ctypes.POINTER(ctypes.c_float)
c_uint8_p = ctypes.POINTER(ctypes.c_uint8)
c_uint32_p = ctypes.POINTER(ctypes.c_uint32)
c_size_t_p = ctypes.POINTER(ctypes.c_size_t)
c_int = ctypes.c_int  # C enums
ABI_VERSION = 1
# smash_progress_fn: int (*)(void* user, uint64_t done, uint64_t total)
PROGRESS_FN = ctypes.CFUNCTYPE(ctypes.c_int, ctypes.c_void_p, ctypes.c_uint64, ctypes.c_uint64)


class Options(ctypes.Structure):
    _fields_ = [
        ("precision", c_int),
        ("threads", ctypes.c_uint32),
        ("instruction_budget", ctypes.c_uint64),
        ("debug", ctypes.c_int32),
        ("stats", ctypes.c_int32),
    ]


class Sampler(ctypes.Structure):
    _fields_ = [("mag", c_int), ("min", c_int), ("mip", c_int), ("wrap", c_int * 3)]


class Stats(ctypes.Structure):
    _fields_ = [
        ("vertices", ctypes.c_uint64),
        ("triangles", ctypes.c_uint64),
        ("instructions", ctypes.c_uint64 * 2),
        ("fragments_shaded", ctypes.c_uint64),
        ("fragments_killed", ctypes.c_uint64),
        ("fragments_written", ctypes.c_uint64),
        ("helper_lanes", ctypes.c_uint64),
        ("texture_lookups", ctypes.c_uint64),
    ]


class LevelStats(ctypes.Structure):
    _fields_ = [
        ("invocations", ctypes.c_uint64),
        ("instructions", ctypes.c_uint64),
        ("texture_lookups", ctypes.c_uint64),
    ]


ctx_p = ctypes.c_void_p
tex_p = ctypes.c_void_p
S = c_int  # smash_status

# name: (restype, argtypes)
_PROTOTYPES = {
    "smash_version": (ctypes.c_char_p, []),
    "smash_abi_version": (ctypes.c_uint32, []),
    "smash_status_name": (ctypes.c_char_p, [c_int]),
    "smash_last_global_error": (ctypes.c_char_p, []),
    "smash_last_error": (ctypes.c_char_p, [ctx_p]),
    "smash_options_init": (None, [ctypes.POINTER(Options)]),
    "smash_sampler_init": (None, [ctypes.POINTER(Sampler)]),
    "smash_context_create": (S, [ctypes.POINTER(Options), ctypes.POINTER(ctx_p)]),
    "smash_context_destroy": (S, [ctx_p]),
    "smash_load": (S, [ctx_p, ctypes.c_char_p, ctypes.c_char_p]),
    "smash_set_limit": (S, [ctx_p, ctypes.c_char_p, ctypes.c_uint64]),
    "smash_get_limit": (S, [ctx_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_uint64)]),
    "smash_limit_name": (ctypes.c_char_p, [ctypes.c_uint32]),
    "smash_attribute_count": (S, [ctx_p, c_uint32_p]),
    "smash_attribute_info": (S, [ctx_p, ctypes.c_uint32, ctypes.POINTER(ctypes.c_char_p), c_uint32_p,
                                 ctypes.POINTER(ctypes.c_int32)]),
    "smash_texture_binding_count": (S, [ctx_p, c_uint32_p]),
    "smash_texture_binding_info": (S, [ctx_p, ctypes.c_uint32, ctypes.POINTER(ctypes.c_char_p),
                                       ctypes.POINTER(c_int), c_uint32_p]),
    "smash_set_attribute": (S, [ctx_p, ctypes.c_char_p, c_float_p, ctypes.c_size_t]),
    "smash_get_attribute": (S, [ctx_p, ctypes.c_char_p, c_float_p, ctypes.c_size_t, c_size_t_p]),
    "smash_texture_create_ex": (S, [c_int, c_int, ctypes.c_uint32, ctypes.c_uint32, ctypes.c_uint32,
                                    ctypes.c_uint32, c_float_p, ctypes.POINTER(tex_p)]),
    "smash_texture_load": (S, [ctypes.c_char_p, c_int, ctypes.POINTER(tex_p)]),
    "smash_texture_destroy": (S, [tex_p]),
    "smash_texture_info": (S, [tex_p, ctypes.POINTER(c_int), ctypes.POINTER(c_int), c_uint32_p, c_uint32_p,
                               c_uint32_p, c_uint32_p]),
    "smash_texture_write": (S, [tex_p, c_float_p, ctypes.c_size_t]),
    "smash_texture_read": (S, [tex_p, c_float_p, ctypes.c_size_t]),
    "smash_texture_save": (S, [tex_p, ctypes.c_char_p]),
    "smash_bind_texture": (S, [ctx_p, ctypes.c_char_p, tex_p, ctypes.POINTER(Sampler)]),
    "smash_set_framebuffer": (S, [ctx_p, ctypes.c_uint32, ctypes.c_uint32]),
    "smash_framebuffer_size": (S, [ctx_p, c_uint32_p, c_uint32_p]),
    "smash_clear": (S, [ctx_p, c_float_p]),
    "smash_set_depth_test": (S, [ctx_p, c_int]),
    "smash_set_cull": (S, [ctx_p, c_int]),
    "smash_set_precision": (S, [ctx_p, c_int]),
    "smash_set_engine": (S, [ctx_p, c_int]),
    "smash_set_native_object": (S, [ctx_p, ctypes.c_char_p]),
    "smash_get_engine": (S, [ctx_p, ctypes.POINTER(c_int)]),
    "smash_last_engine": (S, [ctx_p, ctypes.c_uint32, ctypes.POINTER(c_int)]),
    "smash_set_threads": (S, [ctx_p, ctypes.c_uint32]),
    "smash_set_instruction_budget": (S, [ctx_p, ctypes.c_uint64]),
    "smash_set_budget": (S, [ctx_p, ctypes.c_char_p, ctypes.c_uint64]),
    "smash_get_budget": (S, [ctx_p, ctypes.c_char_p, ctypes.POINTER(ctypes.c_uint64)]),
    "smash_budget_name": (ctypes.c_char_p, [ctypes.c_uint32]),
    "smash_set_progress_callback": (S, [ctx_p, PROGRESS_FN, ctypes.c_void_p]),
    "smash_draw_elements": (S, [ctx_p, c_int, ctypes.c_uint32, ctypes.POINTER(c_float_p), c_uint32_p,
                                ctypes.c_uint32, c_uint32_p, ctypes.c_size_t]),
    "smash_draw_arrays": (S, [ctx_p, c_int, ctypes.c_uint32, ctypes.POINTER(c_float_p), c_uint32_p,
                              ctypes.c_uint32, ctypes.c_uint32]),
    "smash_read_framebuffer": (S, [ctx_p, c_uint8_p, ctypes.c_size_t]),
    "smash_read_framebuffer_float": (S, [ctx_p, c_float_p, ctypes.c_size_t]),
    "smash_write_image": (S, [ctx_p, ctypes.c_char_p]),
    "smash_write_image_channels": (S, [ctx_p, ctypes.c_char_p, ctypes.c_uint32]),
    "smash_set_stats": (S, [ctx_p, ctypes.c_int32]),
    "smash_get_stats": (S, [ctx_p, ctypes.POINTER(Stats)]),
    "smash_get_level_stats": (S, [ctx_p, ctypes.POINTER(LevelStats), ctypes.c_uint32, c_uint32_p]),
    "smash_get_indices_referenced": (S, [ctx_p, ctypes.POINTER(ctypes.c_uint64)]),
    "smash_trace_pixel": (S, [ctx_p, ctypes.c_uint32, ctypes.c_uint32, ctypes.c_uint32]),
    "smash_trace_result": (S, [ctx_p, c_int, ctypes.POINTER(ctypes.c_char_p)]),
    # scenes
    "smash_render_scene": (S, [ctx_p, ctypes.c_char_p, ctypes.c_uint32, ctypes.c_uint32]),
    "smash_render_scene_to_file": (S, [ctx_p, ctypes.c_char_p, ctypes.c_char_p]),
}


class LibraryNotFound(OSError):
    """libsmash.so could not be found or loaded."""


def _packaged() -> Optional[Path]:
    """The libsmash.so a wheel carries (smash/_runtime/, put there by the build backend)."""
    found = sorted((Path(__file__).resolve().parent / "_runtime").glob("libsmash.so*"))
    return found[0] if found else None


def _candidates() -> list[Path]:
    """libsmash.so in the build trees above this file (a source checkout)."""
    out = []
    for parent in Path(__file__).resolve().parents:
        for build in sorted(parent.glob("build*")):
            lib = build / "libsmash" / "libsmash.so"
            if lib.is_file():
                out.append(lib)
        if (parent / "libsmash" / "include" / "smash" / "smash.h").is_file():
            break  # the source root: stop here
    return out


def _from_pkg_config() -> Optional[Path]:
    """libsmash.so in the libdir of pkg-config's smash.pc (a `cmake --install` prefix on PKG_CONFIG_PATH)."""
    try:
        done = subprocess.run(["pkg-config", "--variable=libdir", "smash"], capture_output=True, text=True,
                              timeout=10, check=False)
    except (OSError, subprocess.SubprocessError):
        return None
    libdir = done.stdout.strip()
    if done.returncode != 0 or not libdir:
        return None
    lib = Path(libdir) / "libsmash.so"
    return lib if lib.exists() else None


def library_path() -> Optional[str]:
    """The path the package loads the library from (None: the system loader decides).

    In order: the environment variable SMASH_LIBRARY; the library the installed wheel carries; a build
    tree of the source checkout this file lies in (build*/libsmash/libsmash.so); the libdir of
    pkg-config's smash.pc (an install prefix on PKG_CONFIG_PATH); the system's loader
    (ctypes.util.find_library, e.g. after `cmake --install` into /usr/local and ldconfig)."""
    env = os.environ.get("SMASH_LIBRARY")
    if env:
        return env
    for lookup in (_packaged, lambda: next(iter(_candidates()), None), _from_pkg_config):  # lazily, in order
        found = lookup()
        if found is not None:
            return str(found)
    return ctypes.util.find_library("smash")


_lib = None
_lock = threading.Lock()


def lib() -> ctypes.CDLL:
    """The loaded library, its prototypes declared (loaded on first use)."""
    global _lib
    with _lock:
        if _lib is not None:
            return _lib
        path = library_path()
        if not path:
            raise LibraryNotFound(
                "libsmash.so not found: install the package from a wheel that carries it (pip install ./python, "
                "python/README.md), put an install prefix's lib/pkgconfig on PKG_CONFIG_PATH (after "
                "`cmake --install build --prefix PREFIX`), or set SMASH_LIBRARY to its path "
                "(build/libsmash/libsmash.so after `cmake --build build --target smash_c`)")
        try:
            handle = ctypes.CDLL(path)
        except OSError as e:
            raise LibraryNotFound(f"cannot load the SMASH library '{path}': {e}; "
                                  "set SMASH_LIBRARY to a libsmash.so built from this checkout") from e
        for name, (restype, argtypes) in _PROTOTYPES.items():
            try:
                f = getattr(handle, name)
            except AttributeError as e:
                raise LibraryNotFound(f"'{path}' has no function {name}: it is not a libsmash.so of this version; "
                                      "rebuild it or point SMASH_LIBRARY at a matching one") from e
            f.restype = restype
            f.argtypes = argtypes
        abi = handle.smash_abi_version()
        if abi != ABI_VERSION:
            raise LibraryNotFound(f"'{path}' has C ABI version {abi}; this package needs {ABI_VERSION}")
        _lib = handle
        return _lib
