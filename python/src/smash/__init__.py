"""Python bindings of the SMASH machine through its C ABI (libsmash.so, smash.h).

A Context loads an artifact pair (NAME.smb + NAME.json), takes attributes and
textures by the names the artifact declares, draws vertex arrays, and gives
the framebuffer back as numpy arrays or writes it as an image. Every failure
raises a subclass of Error carrying the status and the library's message;
the context stays usable after it.
"""

from __future__ import annotations

import ctypes
import enum
import json
import operator
import os
import re
from typing import Any, Callable, Dict, Iterable, Optional, Sequence, Tuple, Type, TypeVar, Union

import numpy as np
import numpy.typing as npt

from . import _lib
from ._lib import LibraryNotFound, library_path
from . import camera, geometry  # helpers: matrices as scenes build them, the scenes' meshes

__all__ = [
    "Context", "Texture", "Error", "InvalidHandleError", "InvalidArgumentError", "SmashIOError",
    "FormatError", "MismatchError", "UnknownNameError", "StateError", "MachineError", "InternalError",
    "BusyError", "BudgetError", "CancelledError", "budget_names",
    "LibraryNotFound", "Status", "Precision", "Engine", "Primitive", "DepthTest", "Cull", "TextureTarget", "TexelFormat",
    "Filter", "MipFilter", "Wrap", "version", "library_path", "limit_names",
    "__version__", "camera", "geometry",
]

PathLike = Union[str, "os.PathLike[str]"]
# progress(done, total) during a draw; False cancels it (Context.set_progress).
ProgressCallback = Callable[[int, int], Optional[bool]]


def _package_version() -> str:
    """The package's version: its metadata when installed, else the checkout's VERSION file (python/src
    on PYTHONPATH). One number for the library, shc and this package (version() is the library's)."""
    try:
        from importlib.metadata import PackageNotFoundError, version as _dist_version
        try:
            return _dist_version("sh-smash")
        except PackageNotFoundError:
            pass
    except ImportError:  # Python < 3.8
        pass
    version_file = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "VERSION")
    try:
        with open(version_file, encoding="utf-8") as f:
            return f.read().strip()
    except OSError:
        return "0+unknown"


__version__: str = _package_version()


# ---- enums (the fixed values of smash.h) ---------------------------------------

class Status(enum.IntEnum):
    OK = 0
    INVALID_HANDLE = 1
    INVALID_ARGUMENT = 2
    IO = 3
    FORMAT = 4
    MISMATCH = 5
    UNKNOWN_NAME = 6
    STATE = 7
    MACHINE = 8
    INTERNAL = 9
    BUSY = 10
    BUDGET = 11
    CANCELLED = 12


class Precision(enum.IntEnum):
    REFERENCE = 0
    ACCURATE = 1
    FAST = 2
    HALF = 3


class Engine(enum.IntEnum):
    """Which engine runs the programs (docs/engine.md): AUTO picks the fastest available for the program
    (today the interpreter); NATIVE makes a draw fail with StateError where the program has no trusted
    native code, which in this build is always."""
    AUTO = 0
    INTERPRETER = 1
    NATIVE = 2


class Primitive(enum.IntEnum):
    TRIANGLES = 0
    TRIANGLE_STRIP = 1
    TRIANGLE_FAN = 2


class DepthTest(enum.IntEnum):
    OFF = 0
    LESS = 1
    LESS_EQUAL = 2
    ALWAYS = 3


class Cull(enum.IntEnum):
    NONE = 0
    BACK = 1
    FRONT = 2


class TextureTarget(enum.IntEnum):
    TEX1D = 0
    TEX2D = 1
    TEX3D = 2
    CUBE = 3


class TexelFormat(enum.IntEnum):
    U8 = 0
    U16 = 1
    F16 = 2
    F32 = 3


class Filter(enum.IntEnum):
    NEAREST = 0
    LINEAR = 1


class MipFilter(enum.IntEnum):
    NONE = 0
    NEAREST = 1
    LINEAR = 2


class Wrap(enum.IntEnum):
    REPEAT = 0
    CLAMP = 1
    MIRROR = 2


# What an enum argument takes: the member, or its name in any case ("accurate", "LESS", "2d").
PrecisionArg = Union[Precision, str]
EngineArg = Union[Engine, str]
PrimitiveArg = Union[Primitive, str]
DepthTestArg = Union[DepthTest, str]
CullArg = Union[Cull, str]
TextureTargetArg = Union[TextureTarget, str]
TexelFormatArg = Union[TexelFormat, str]
FilterArg = Union[Filter, str]
MipFilterArg = Union[MipFilter, str]
WrapArg = Union[Wrap, str]
# Arrays of numbers: numpy arrays or nested sequences.
ArrayLike = Union[np.ndarray, Sequence[Any]]

_TARGET_NAMES = {"1d": TextureTarget.TEX1D, "2d": TextureTarget.TEX2D, "3d": TextureTarget.TEX3D,
                 "cube": TextureTarget.CUBE}


E = TypeVar("E", bound=enum.IntEnum)


def _enum(cls: Type[E], value: Union[E, str, int], what: str) -> E:
    """An enum member from a member, an int or a (case-insensitive) name."""
    if isinstance(value, cls):
        return value
    if isinstance(value, str):
        key = value.strip().lower()
        if cls is TextureTarget and key in _TARGET_NAMES:
            return _TARGET_NAMES[key]
        for m in cls:
            if m.name.lower() == key:
                return m
        names = ", ".join(m.name.lower() for m in cls)
        raise InvalidArgumentError(Status.INVALID_ARGUMENT, f"{what}: '{value}' is not one of {names}")
    try:
        return cls(int(value))
    except (ValueError, TypeError):
        raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                   f"{what}: {value!r} is not one of {[int(m) for m in cls]}") from None


# ---- errors ----------------------------------------------------------------------

class Error(Exception):
    """A failed call: `status` (Status) and `message` (what failed, where, what to do, in Python's
    names: "Context.load()" where the C library says smash_load); `c_message` is the library's own
    text (smash_last_global_error), which names the C function."""

    def __init__(self, status: int, message: str, c_message: Optional[str] = None):
        self.status: Union[Status, int] = Status(status) if status in Status._value2member_map_ else status
        self.message: str = message
        self.c_message: str = message if c_message is None else c_message
        super().__init__(f"{message} [{getattr(self.status, 'name', self.status)}]")


class InvalidHandleError(Error):
    pass


class InvalidArgumentError(Error, ValueError):
    pass


class SmashIOError(Error, OSError):
    def __init__(self, status: int, message: str, c_message: Optional[str] = None):
        Error.__init__(self, status, message, c_message)

    def __str__(self) -> str:
        return Error.__str__(self)


class FormatError(Error):
    pass


class MismatchError(Error):
    pass


class UnknownNameError(Error):
    pass


class StateError(Error):
    pass


class MachineError(Error):
    pass


class BusyError(Error):
    """Another thread is inside a call on the same Context (SMASH_ERROR_BUSY): calls on one
    Context must not overlap. Nothing was changed; wait for that call, or give each thread
    its own Context."""


class InternalError(Error):
    pass


class BudgetError(Error):
    """A budget of the Context exceeded (SMASH_ERROR_BUDGET): the message names it ("memory_bytes",
    "draw_instructions") and by how much; raise it with Context.set_budget (docs/limits.md)."""


class CancelledError(Error):
    """A draw cancelled by its progress callback (SMASH_ERROR_CANCELLED); the framebuffer holds a
    partial image."""


_ERRORS = {
    Status.INVALID_HANDLE: InvalidHandleError, Status.INVALID_ARGUMENT: InvalidArgumentError,
    Status.IO: SmashIOError, Status.FORMAT: FormatError, Status.MISMATCH: MismatchError,
    Status.UNKNOWN_NAME: UnknownNameError, Status.STATE: StateError, Status.MACHINE: MachineError,
    Status.INTERNAL: InternalError, Status.BUSY: BusyError,
    Status.BUDGET: BudgetError, Status.CANCELLED: CancelledError,
}


# The C library's messages start with the function that failed ("smash_set_attribute: ...") and
# name C functions in their advice ("call smash_load first"); a Python user reads Python's names.
_C_FUNCTION_PREFIX = re.compile(r"^smash_[a-z0-9_]+: ")
_C_FUNCTION = re.compile(r"\bsmash_[a-z0-9_]+\b")
_PYTHON_NAMES = {"smash_context_create": "smash.Context()", "smash_texture_create": "smash.Texture()",
                 "smash_texture_create_ex": "smash.Texture()", "smash_texture_load": "smash.Texture.load()",
                 "smash_get_attribute": "Context.attribute()", "smash_write_image_channels": "Context.write_image()",
                 "smash_read_framebuffer": "Context.framebuffer()", "smash_get_stats": "Context.stats()"}


def _python_name(c_name: str) -> str:
    if c_name in _PYTHON_NAMES:
        return _PYTHON_NAMES[c_name]
    name = c_name[len("smash_"):]
    if hasattr(Context, name):
        return f"Context.{name}()"
    if name.startswith("texture_") and hasattr(Texture, name[len("texture_"):]):
        return f"Texture.{name[len('texture_'):]}()"
    return c_name


def _python_message(c_message: str) -> str:
    """The library's message in Python's words: without the C function in front, Python's names inside."""
    return _C_FUNCTION.sub(lambda m: _python_name(m.group(0)), _C_FUNCTION_PREFIX.sub("", c_message))


def _raise(status: int, handle: Optional[ctypes.c_void_p] = None) -> None:
    if status == Status.OK:
        return
    lib = _lib.lib()
    # The calling thread's own last failure: the call that just failed, even
    # when another thread fails on the same context meanwhile.
    msg = lib.smash_last_global_error()
    text = msg.decode("utf-8", "replace") if msg else "(no message)"
    raise _ERRORS.get(status, Error)(status, _python_message(text), text)


def _bytes(s: Any, what: str) -> bytes:
    if isinstance(s, bytes):
        return s
    if isinstance(s, (str, os.PathLike)):
        return os.fsencode(s)
    raise InvalidArgumentError(Status.INVALID_ARGUMENT, f"{what} must be a str or a path, not {type(s).__name__}")


def _floats(values: Any, what: str) -> np.ndarray:
    try:
        a = np.ascontiguousarray(np.asarray(values, dtype=np.float32).reshape(-1))
    except (ValueError, TypeError) as e:
        raise InvalidArgumentError(Status.INVALID_ARGUMENT, f"{what}: not a sequence of numbers ({e})") from None
    return a


def _fptr(a: np.ndarray):
    return a.ctypes.data_as(_lib.c_float_p)


def version() -> str:
    """The library's version, "MAJOR.MINOR.PATCH"."""
    return _lib.lib().smash_version().decode()


def limit_names() -> Tuple[str, ...]:
    """The names of the limits Context.set_limit takes (docs/limits.md), in the library's order."""
    lib, out = _lib.lib(), []
    while True:
        name = lib.smash_limit_name(len(out))
        if name is None:
            return tuple(out)
        out.append(name.decode())


def budget_names() -> Tuple[str, ...]:
    """The names of the budgets Context.set_budget takes (docs/limits.md), in the library's order."""
    lib, out = _lib.lib(), []
    while True:
        name = lib.smash_budget_name(len(out))
        if name is None:
            return tuple(out)
        out.append(name.decode())


# ---- textures ----------------------------------------------------------------------

_DTYPE_FORMATS = {np.dtype(np.uint8): (TexelFormat.U8, 255.0), np.dtype(np.uint16): (TexelFormat.U16, 65535.0),
                  np.dtype(np.float16): (TexelFormat.F16, 1.0), np.dtype(np.float32): (TexelFormat.F32, 1.0),
                  np.dtype(np.float64): (TexelFormat.F32, 1.0)}


class Texture:
    """An image the machine samples: 1D, 2D, 3D or cube, u8/u16/f16/f32 texels.

    Texture(array) makes one from a numpy array: (H, W) or (H, W, C) for 2D,
    (W,) or (W, C) with target="1d", (D, H, W, C) for 3D, (6, S, S, C) for a
    cube. The texel format follows the dtype (uint8 -> u8, uint16 -> u16,
    float16 -> f16, float32/64 -> f32) unless `format` is given, which then
    quantizes float data in 0..1. Texture.load(path) reads an image file.
    """

    def __init__(self, data: Optional[ArrayLike] = None, *, format: Optional[TexelFormatArg] = None,
                 target: TextureTargetArg = "2d", _handle: Optional[ctypes.c_void_p] = None):
        self._handle = None
        if _handle is not None:
            self._handle = _handle
            return
        if data is None:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT, "Texture: give an array (or use Texture.load)")
        arr = np.asarray(data)
        tgt = _enum(TextureTarget, target, "target")
        if arr.dtype not in _DTYPE_FORMATS:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"Texture: dtype {arr.dtype} is not one of uint8, uint16, float16, float32")
        fmt, scale = _DTYPE_FORMATS[arr.dtype]
        if format is not None:
            fmt = _enum(TexelFormat, format, "format")
        w, h, d, c = self._shape(arr, tgt)
        values = np.ascontiguousarray(arr.astype(np.float64).reshape(-1) / scale, dtype=np.float32)
        out = ctypes.c_void_p()
        _raise(_lib.lib().smash_texture_create_ex(int(tgt), int(fmt), c, w, h, d, _fptr(values), ctypes.byref(out)))
        self._handle = out

    @staticmethod
    def _shape(arr: np.ndarray, tgt: TextureTarget) -> Tuple[int, int, int, int]:
        s = arr.shape
        if tgt == TextureTarget.TEX1D:
            if arr.ndim == 1:
                return s[0], 1, 1, 1
            if arr.ndim == 2:
                return s[0], 1, 1, s[1]
        elif tgt == TextureTarget.TEX2D:
            if arr.ndim == 2:
                return s[1], s[0], 1, 1
            if arr.ndim == 3:
                return s[1], s[0], 1, s[2]
        elif arr.ndim == 4:
            return s[2], s[1], s[0], s[3]
        raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                   f"Texture: an array of shape {s} does not make a {tgt.name} texture "
                                   "(2D: (H, W) or (H, W, C); 1D: (W,) or (W, C); 3D/cube: (D, H, W, C))")

    @classmethod
    def load(cls, path: PathLike, target: TextureTargetArg = "2d") -> "Texture":
        """Reads an image file (PNG, EXR, TIFF, ... through OpenImageIO)."""
        out = ctypes.c_void_p()
        tgt = _enum(TextureTarget, target, "target")
        _raise(_lib.lib().smash_texture_load(_bytes(path, "path"), int(tgt), ctypes.byref(out)))
        return cls(_handle=out)

    def _h(self):
        if self._handle is None:
            raise InvalidHandleError(Status.INVALID_HANDLE, "the texture is closed")
        return self._handle

    def info(self) -> Dict[str, Any]:
        t, f = ctypes.c_int(), ctypes.c_int()
        c, w, h, d = (ctypes.c_uint32() for _ in range(4))
        _raise(_lib.lib().smash_texture_info(self._h(), ctypes.byref(t), ctypes.byref(f), ctypes.byref(c),
                                             ctypes.byref(w), ctypes.byref(h), ctypes.byref(d)))
        return {"target": TextureTarget(t.value), "format": TexelFormat(f.value), "channels": c.value,
                "width": w.value, "height": h.value, "depth": d.value}

    @property
    def shape(self) -> Tuple[int, ...]:
        """The numpy shape read() returns."""
        i = self.info()
        if i["target"] == TextureTarget.TEX1D:
            return (i["width"], i["channels"])
        if i["target"] == TextureTarget.TEX2D:
            return (i["height"], i["width"], i["channels"])
        return (i["depth"], i["height"], i["width"], i["channels"])

    def read(self, dtype: npt.DTypeLike = np.float32) -> np.ndarray:
        """Level-0 texels; float32 (0..1 for u8/u16), or dtype uint8/uint16 to get back the stored integers."""
        shape = self.shape
        out = np.empty(int(np.prod(shape)), dtype=np.float32)
        _raise(_lib.lib().smash_texture_read(self._h(), _fptr(out), out.size))
        out = out.reshape(shape)
        dt = np.dtype(dtype)
        if dt == np.uint8:
            return np.rint(out * 255.0).astype(np.uint8)
        if dt == np.uint16:
            return np.rint(out.astype(np.float64) * 65535.0).astype(np.uint16)
        return out.astype(dt, copy=False)

    def write(self, data: ArrayLike) -> None:
        """Replaces level-0 texels (an array of the shape read() returns)."""
        arr = np.asarray(data)
        scale = _DTYPE_FORMATS.get(arr.dtype, (None, 1.0))[1]
        values = np.ascontiguousarray(arr.astype(np.float64).reshape(-1) / scale, dtype=np.float32)
        _raise(_lib.lib().smash_texture_write(self._h(), _fptr(values), values.size))

    def save(self, path: PathLike) -> None:
        _raise(_lib.lib().smash_texture_save(self._h(), _bytes(path, "path")))

    def close(self) -> None:
        if self._handle is not None:
            h, self._handle = self._handle, None
            _raise(_lib.lib().smash_texture_destroy(h))

    def __enter__(self) -> "Texture":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass


# ---- contexts -----------------------------------------------------------------------

class Context:
    """A SMASH machine with its state (program, attributes, textures, framebuffer).

    Context(precision="accurate", threads=0, instruction_budget=None,
    debug=False, stats=False, engine="auto"); threads=0 (the default, as shc's) uses every core,
    threads=N that many (the image does not depend on the thread count). Use it as a context
    manager, or call close().

    Threads: a Context is used by one thread at a time. Contexts are independent, so each
    thread may render with its own at once, and a Context may be handed from one thread to
    another between calls; but calls on one Context must not overlap: a call made while
    another thread is inside a call on the same Context raises BusyError at once (nothing
    is changed) instead of waiting or racing. Each error carries the message of its own
    call, whatever other threads do meanwhile. A Texture shared between contexts must not
    be written while another thread draws with it.
    """

    def __init__(self, precision: PrecisionArg = "accurate", threads: int = 0, instruction_budget: Optional[int] = None,
                 debug: bool = False, stats: bool = False, engine: EngineArg = "auto"):
        self._handle = None
        lib = _lib.lib()
        opts = _lib.Options()
        lib.smash_options_init(ctypes.byref(opts))
        opts.precision = int(_enum(Precision, precision, "precision"))
        opts.threads = int(threads)
        if instruction_budget is not None:
            opts.instruction_budget = int(instruction_budget)
        opts.debug = 1 if debug else 0
        opts.stats = 1 if stats else 0
        kind = _enum(Engine, engine, "engine")  # before creating: a bad name leaves nothing to close
        out = ctypes.c_void_p()
        _raise(lib.smash_context_create(ctypes.byref(opts), ctypes.byref(out)))
        self._handle = out
        self.set_engine(kind)

    # -- lifetime
    def close(self) -> None:
        if self._handle is not None:
            h, self._handle = self._handle, None
            _raise(_lib.lib().smash_context_destroy(h))

    def __enter__(self) -> "Context":
        return self

    def __exit__(self, *exc) -> None:
        self.close()

    def __del__(self) -> None:
        try:
            self.close()
        except Exception:
            pass

    def _h(self):
        if self._handle is None:
            raise InvalidHandleError(Status.INVALID_HANDLE, "the context is closed")
        return self._handle

    def _call(self, name: str, *args) -> None:
        h = self._h()
        _raise(getattr(_lib.lib(), name)(h, *args), h)

    @property
    def last_error(self) -> str:
        m = _lib.lib().smash_last_error(self._handle)
        return m.decode("utf-8", "replace") if m else ""

    # -- program
    def load(self, smb: PathLike, manifest: Optional[PathLike] = None) -> None:
        """Loads NAME.smb; checks it against `manifest`, or against NAME.json beside it if that exists."""
        self._call("smash_load", _bytes(smb, "smb"), None if manifest is None else _bytes(manifest, "manifest"))

    def set_limit(self, name: str, value: int) -> None:
        """Changes a limit of the .smb files this context's later load() calls read (docs/limits.md), by the
        name `shc --limit` uses, e.g. set_limit("max_file_bytes", 256 << 20). An unknown name raises
        UnknownNameError, a value out of range InvalidArgumentError; the limits then stay as they were."""
        try:
            v = operator.index(value)
        except TypeError:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"set_limit('{name}'): {value!r} is not a whole number") from None
        if not 0 <= v < 1 << 64:  # ctypes would wrap it silently
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"set_limit('{name}'): {v} is out of range; limits are from 1 up")
        self._call("smash_set_limit", name.encode(), v)

    def limit(self, name: str) -> int:
        """The current value of a limit (see set_limit)."""
        v = ctypes.c_uint64()
        self._call("smash_get_limit", name.encode(), ctypes.byref(v))
        return v.value

    @property
    def limits(self) -> Dict[str, int]:
        """name -> value of every limit of this context's loads."""
        return {n: self.limit(n) for n in limit_names()}

    @property
    def attributes(self) -> Dict[str, Dict[str, Any]]:
        """name -> {"count": values set_attribute takes, "hidden": computed by the program}."""
        lib, h = _lib.lib(), self._h()
        n = ctypes.c_uint32()
        _raise(lib.smash_attribute_count(h, ctypes.byref(n)), h)
        out = {}
        for i in range(n.value):
            name, count, hidden = ctypes.c_char_p(), ctypes.c_uint32(), ctypes.c_int32()
            _raise(lib.smash_attribute_info(h, i, ctypes.byref(name), ctypes.byref(count), ctypes.byref(hidden)), h)
            out[name.value.decode()] = {"count": count.value, "hidden": bool(hidden.value)}
        return out

    @property
    def textures(self) -> Dict[str, Dict[str, Any]]:
        """name -> {"target": TextureTarget, "channels": n}: the textures the program samples."""
        lib, h = _lib.lib(), self._h()
        n = ctypes.c_uint32()
        _raise(lib.smash_texture_binding_count(h, ctypes.byref(n)), h)
        out = {}
        for i in range(n.value):
            name, target, channels = ctypes.c_char_p(), ctypes.c_int(), ctypes.c_uint32()
            _raise(lib.smash_texture_binding_info(h, i, ctypes.byref(name), ctypes.byref(target),
                                                  ctypes.byref(channels)), h)
            out[name.value.decode()] = {"target": TextureTarget(target.value), "channels": channels.value}
        return out

    def set_attribute(self, name: str, values: Union[float, ArrayLike]) -> None:
        """Sets an attribute: its components, or a matrix as 16 (or 12) values row-major / a 4x4 array."""
        a = _floats(values, f"set_attribute('{name}')")
        self._call("smash_set_attribute", name.encode(), _fptr(a), a.size)

    def attribute(self, name: str) -> np.ndarray:
        """The attribute's values (float32; 16 row-major for a matrix)."""
        h, lib = self._h(), _lib.lib()
        count = ctypes.c_size_t()
        _raise(lib.smash_get_attribute(h, name.encode(), None, 0, ctypes.byref(count)), h)
        out = np.empty(count.value, dtype=np.float32)
        _raise(lib.smash_get_attribute(h, name.encode(), _fptr(out), out.size, ctypes.byref(count)), h)
        return out

    def bind_texture(self, name: str, texture: Union[Texture, ArrayLike, PathLike], *, mag: FilterArg = "linear",
                     min: FilterArg = "linear", mip: MipFilterArg = "none",
                     wrap: Union[WrapArg, Sequence[WrapArg]] = "repeat",
                     format: Optional[TexelFormatArg] = None) -> Texture:
        """Binds a Texture, a numpy array (see Texture) or an image file path to the program's `name`.

        wrap is one mode or three (s, t, r). Returns the Texture bound.
        """
        if isinstance(texture, Texture):
            tex = texture
        elif isinstance(texture, (str, bytes, os.PathLike)):
            try:
                target = self.textures.get(name, {}).get("target", TextureTarget.TEX2D)
            except Error:  # no program yet: smash_bind_texture reports it
                target = TextureTarget.TEX2D
            tex = Texture.load(texture, target)
        else:
            tex = Texture(texture, format=format)
        s = _lib.Sampler()
        _lib.lib().smash_sampler_init(ctypes.byref(s))
        s.mag = int(_enum(Filter, mag, "mag"))
        s.min = int(_enum(Filter, min, "min"))
        s.mip = int(_enum(MipFilter, mip, "mip"))
        wraps = [wrap] * 3 if isinstance(wrap, (str, int, Wrap)) else list(wrap)
        if len(wraps) != 3:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT, "wrap: one mode or three (s, t, r)")
        for i, w in enumerate(wraps):
            s.wrap[i] = int(_enum(Wrap, w, "wrap"))
        self._call("smash_bind_texture", name.encode(), tex._h(), ctypes.byref(s))
        return tex

    # -- render state
    def set_framebuffer(self, width: int, height: int) -> None:
        self._call("smash_set_framebuffer", int(width), int(height))

    @property
    def framebuffer_size(self) -> Tuple[int, int]:
        w, h = ctypes.c_uint32(), ctypes.c_uint32()
        self._call("smash_framebuffer_size", ctypes.byref(w), ctypes.byref(h))
        return w.value, h.value

    def clear(self, rgba: Sequence[float] = (0.0, 0.0, 0.0, 1.0)) -> None:
        c = _floats(rgba, "clear")
        if c.size != 4:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT, f"clear: 4 values (r, g, b, a), {c.size} given")
        self._call("smash_clear", _fptr(c))

    def set_depth_test(self, test: DepthTestArg) -> None:
        self._call("smash_set_depth_test", int(_enum(DepthTest, test, "depth test")))

    def set_cull(self, cull: CullArg) -> None:
        self._call("smash_set_cull", int(_enum(Cull, cull, "cull")))

    def set_precision(self, precision: PrecisionArg) -> None:
        self._call("smash_set_precision", int(_enum(Precision, precision, "precision")))

    def set_engine(self, engine: EngineArg) -> None:
        """Engine.AUTO, INTERPRETER or NATIVE (or its name). NATIVE is accepted here; the draw that needs
        native code the program lacks raises StateError and leaves the framebuffer as it was."""
        self._call("smash_set_engine", int(_enum(Engine, engine, "engine")))

    @property
    def engine(self) -> Engine:
        out = ctypes.c_int()
        self._call("smash_get_engine", ctypes.byref(out))
        return Engine(out.value)

    @engine.setter
    def engine(self, engine: EngineArg) -> None:
        self.set_engine(engine)

    def set_native_object(self, path: Optional[str]) -> None:
        """Take native code from this object (made by `shc native -o`) instead of the per-user cache;
        None goes back to the cache (docs/native.md)."""
        self._call("smash_set_native_object", None if path is None else os.fsencode(path))

    def last_engine(self, level: int) -> Optional[Engine]:
        """The engine that ran level 0 (vertex) or 1 (fragment) in the last draw that completed since
        load(), never AUTO; None before such a draw."""
        if level not in (0, 1):
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"last_engine: level {level!r} does not exist; give 0 (vertex) or 1 (fragment)")
        out = ctypes.c_int()
        h = self._h()
        status = _lib.lib().smash_last_engine(h, int(level), ctypes.byref(out))
        if status == Status.STATE:
            return None
        _raise(status, h)
        return Engine(out.value)

    def set_threads(self, threads: int) -> None:
        self._call("smash_set_threads", int(threads))

    def set_instruction_budget(self, budget: int) -> None:
        self._call("smash_set_instruction_budget", int(budget))

    # -- budgets and progress (docs/limits.md, "Budgets" and "Progress and cancelling")
    def set_budget(self, name: str, value: int) -> None:
        """Sets a budget of this Context by name: "memory_bytes" (bytes it may hold: framebuffer,
        depth, bound textures with their MIP chains, a draw's vertices; default 4 GiB) or
        "draw_instructions" (lane-instructions one draw may run; default 2**36). Going over one
        raises BudgetError; an unknown name UnknownNameError, a value out of range
        InvalidArgumentError."""
        try:
            v = operator.index(value)
        except TypeError:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"set_budget('{name}'): {value!r} is not a whole number") from None
        if not 0 <= v < 1 << 64:  # ctypes would wrap it silently
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"set_budget('{name}'): {v} is out of range; budgets are from 1 up")
        self._call("smash_set_budget", name.encode(), v)

    def budget(self, name: str) -> int:
        """The current value of a budget (see set_budget)."""
        v = ctypes.c_uint64()
        self._call("smash_get_budget", name.encode(), ctypes.byref(v))
        return v.value

    @property
    def budgets(self) -> Dict[str, int]:
        """name -> value of every budget of this Context."""
        return {n: self.budget(n) for n in budget_names()}

    def set_progress(self, progress: Optional[ProgressCallback]) -> None:
        """Calls progress(done, total) during each later draw, on the thread that called the draw:
        first with done == 0, then between batches at most about 20 times a second, last with
        done == total (work items: framebuffer tiles, or triangles). Returning False cancels the
        draw, which raises CancelledError; an exception in it cancels the draw too and is raised
        from the draw call. None removes it. It must not call methods of this Context."""
        if progress is None:
            self._call("smash_set_progress_callback", _lib.PROGRESS_FN(), None)
            self._progress = None
            return

        def trampoline(_user, done, total):
            try:
                return 1 if progress(int(done), int(total)) is False else 0
            except BaseException as e:  # KeyboardInterrupt too: it cancels the draw, then is raised
                if getattr(self, "_progress_error", None) is None:
                    self._progress_error = e
                return 1

        fn = _lib.PROGRESS_FN(trampoline)
        self._call("smash_set_progress_callback", fn, None)
        self._progress = fn  # kept alive while the library holds it

    def _draw(self, name: str, progress: Optional[ProgressCallback], *args) -> None:
        # A draw, with `progress` for this draw only when given; an exception its callback raised
        # is raised here, after the library has stopped the draw.
        previous = getattr(self, "_progress", None)
        if progress is not None:
            self.set_progress(progress)
        self._progress_error = None
        try:
            h = self._h()
            status = getattr(_lib.lib(), name)(h, *args)
        finally:
            if progress is not None:
                if previous is None:
                    self.set_progress(None)
                else:
                    self._call("smash_set_progress_callback", previous, None)
                    self._progress = previous
        error, self._progress_error = self._progress_error, None
        if error is not None:
            raise error
        _raise(status, h)

    # -- drawing
    @staticmethod
    def _arrays(arrays: Iterable[ArrayLike]):
        prepared = []
        for i, a in enumerate(arrays):
            a = np.ascontiguousarray(a, dtype=np.float32)
            if a.ndim == 1:
                a = a.reshape(-1, 1)
            if a.ndim != 2:
                raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                           f"array {i} has shape {a.shape}; give (vertices, components)")
            prepared.append(a)
        if not prepared:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT, "no vertex arrays given")
        n = prepared[0].shape[0]
        for i, a in enumerate(prepared):
            if a.shape[0] != n:
                raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                           f"array {i} has {a.shape[0]} vertices, array 0 has {n}")
        ptrs = (_lib.c_float_p * len(prepared))(*[_fptr(a) for a in prepared])
        comps = (ctypes.c_uint32 * len(prepared))(*[a.shape[1] for a in prepared])
        return prepared, ptrs, comps, n

    def draw_elements(self, primitive: PrimitiveArg, arrays: Sequence[ArrayLike], indices: ArrayLike, *,
                      progress: Optional[ProgressCallback] = None) -> None:
        """Draws vertices arrays[k][indices[i]]: one (vertices, components) array per input of the vertex
        program, in declaration order (the position last). progress: a callable for this draw only
        (see set_progress)."""
        prim = _enum(Primitive, primitive, "primitive")
        keep, ptrs, comps, n = self._arrays(arrays)
        idx = np.ascontiguousarray(np.asarray(indices).reshape(-1))
        if idx.size and (idx.min() < 0 or not np.issubdtype(idx.dtype, np.integer)):
            raise InvalidArgumentError(Status.INVALID_ARGUMENT, "indices must be non-negative integers")
        idx = idx.astype(np.uint32)
        self._draw("smash_draw_elements", progress, int(prim), len(keep), ptrs, comps, n,
                   idx.ctypes.data_as(_lib.c_uint32_p), idx.size)

    def draw_arrays(self, primitive: PrimitiveArg, arrays: Sequence[ArrayLike], first: int = 0,
                    count: Optional[int] = None, *, progress: Optional[ProgressCallback] = None) -> None:
        """Draws vertices first .. first + count - 1 of the arrays (count: to the end). progress: a
        callable for this draw only (see set_progress)."""
        prim = _enum(Primitive, primitive, "primitive")
        keep, ptrs, comps, n = self._arrays(arrays)
        if count is None:
            count = n - first
        if first < 0 or count < 0 or first + count > n:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"draw_arrays: vertices {first}..{first + count - 1} are outside the "
                                       f"{n} vertices of the arrays")
        self._draw("smash_draw_arrays", progress, int(prim), len(keep), ptrs, comps, int(first), int(count))

    # -- scenes (docs/scene.md)
    def render_scene(self, scene: PathLike, size: Optional[Tuple[int, int]] = None) -> np.ndarray:
        """Loads the scene file and renders it as `shc render` does (its artifact, attributes, textures,
        meshes and render state; at its resolution, or size=(width, height)); returns framebuffer().
        A mistake in the scene raises FormatError naming the file and the JSON path at fault."""
        width, height = (0, 0) if size is None else (int(size[0]), int(size[1]))
        self._call("smash_render_scene", _bytes(scene, "scene"), width, height)
        return self.framebuffer()

    def render_scene_to_file(self, scene: PathLike, image: Optional[PathLike] = None) -> None:
        """render_scene, then writes the image to `image`, or (None) where `shc render SCENE` writes it:
        the scene's "output" (which must lie inside the scene's folder) or the scene file with .png."""
        self._call("smash_render_scene_to_file", _bytes(scene, "scene"), None if image is None else _bytes(image, "image"))

    # -- results
    def framebuffer(self) -> np.ndarray:
        """(height, width, 4) uint8 RGBA, rows top to bottom: the bytes a PNG of the image holds."""
        w, h = self.framebuffer_size
        out = np.empty((h, w, 4), dtype=np.uint8)
        self._call("smash_read_framebuffer", out.ctypes.data_as(_lib.c_uint8_p), out.size)
        return out

    def framebuffer_float(self) -> np.ndarray:
        """(height, width, 4) float32 RGBA, unclamped."""
        w, h = self.framebuffer_size
        out = np.empty((h, w, 4), dtype=np.float32)
        self._call("smash_read_framebuffer_float", _fptr(out), out.size)
        return out

    def write_image(self, path: PathLike, channels: int = 3) -> None:
        """Writes the framebuffer (format from the extension; channels 3 = RGB or 4 = RGBA)."""
        self._call("smash_write_image_channels", _bytes(path, "path"), int(channels))

    def set_stats(self, enable: bool = True) -> None:
        self._call("smash_set_stats", 1 if enable else 0)

    def stats(self) -> Dict[str, Any]:
        """The counters of the draws so far, and vertex_engine / fragment_engine: the Engine that ran each
        level in the last completed draw (None before one). vertices: vertices shaded (draw_elements shades
        each distinct index once per draw); indices_referenced: the vertices the primitives referenced;
        levels: per level of the programs drawn, a dict of invocations, instructions and texture_lookups."""
        s = _lib.Stats()
        self._call("smash_get_stats", ctypes.byref(s))
        count = ctypes.c_uint32()
        self._call("smash_get_level_stats", None, 0, ctypes.byref(count))
        levels = (_lib.LevelStats * max(1, count.value))()
        self._call("smash_get_level_stats", levels, count.value, ctypes.byref(count))
        indices = ctypes.c_uint64()
        self._call("smash_get_indices_referenced", ctypes.byref(indices))
        return {"vertices": s.vertices, "indices_referenced": indices.value,
                "levels": [{"invocations": lv.invocations, "instructions": lv.instructions,
                            "texture_lookups": lv.texture_lookups} for lv in levels[:count.value]],
                "triangles": s.triangles, "vertex_instructions": s.instructions[0],
                "fragment_instructions": s.instructions[1], "fragments_shaded": s.fragments_shaded,
                "fragments_killed": s.fragments_killed, "fragments_written": s.fragments_written,
                "helper_lanes": s.helper_lanes, "texture_lookups": s.texture_lookups,
                "vertex_engine": self.last_engine(0), "fragment_engine": self.last_engine(1)}

    # -- shader traces (docs/debugging.md)
    _TRACE_NONE = 0xFFFFFFFF
    _TRACE_FORMATS = {"json": 0, "text": 1, "source": 2}

    def trace_pixel(self, x: Optional[int], y: Optional[int], vertex: Optional[int] = None) -> None:
        """Starts a shader trace: the later draws record every fragment rasterized at pixel (x, y) (rows
        from the top; None, None for no pixel) and the vertex of array index `vertex` of the first draw
        that references it. The images are the same bits as untraced draws'. trace_result() ends it."""
        none = Context._TRACE_NONE
        self._call("smash_trace_pixel", none if x is None else x, none if y is None else y,
                   none if vertex is None else vertex)

    def trace_result(self, form: str = "json") -> Union[Dict[str, Any], str]:
        """Ends the trace and returns what the draws recorded: form "json" gives it as data (a dict with
        the keys docs/debugging.md describes), "text" and "source" as the text of `shc trace` and
        `shc trace --source`."""
        if form not in Context._TRACE_FORMATS:
            raise InvalidArgumentError(Status.INVALID_ARGUMENT,
                                       f"trace_result: form {form!r} is not one of json, text, source")
        text = ctypes.c_char_p()
        self._call("smash_trace_result", Context._TRACE_FORMATS[form], ctypes.byref(text))
        out = text.value.decode("utf-8", "replace") if text.value else ""
        return json.loads(out) if form == "json" else out
