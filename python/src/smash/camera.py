"""Camera and transform matrices exactly as scene files build them (docs/scene.md, "Attributes").

Each function returns a (4, 4) float32 matrix, row-major, as Context.set_attribute takes it. The
values are GLM's (glm::lookAt, glm::perspective, glm::rotate, glm::translate, glm::scale and the
matrix product), computed in float32 in GLM's order of operations, with libm's cosf, sinf, tanf and
sqrtf, so they are the same floats as a scene's matrix steps and a C++ host's GLM calls:

    modelview = camera.compose(camera.look_at(eye=(0, 1, 4), center=(0, 0, 0), up=(0, 1, 0)),
                               camera.rotate((0, 1, 0), degrees=30), camera.scale(0.8))
    projection = camera.perspective(45, aspect=width / height, near=0.1, far=100)

is the scene's
    "modelview": [{"lookat": {...}}, {"rotate": {"axis": [0, 1, 0], "degrees": 30}}, {"scale": 0.8}],
    "perspective": {"perspective": {"fovy": 45, "near": 0.1, "far": 100}}
"""

from __future__ import annotations

import ctypes
import ctypes.util
from typing import Optional, Sequence, Union

import numpy as np

__all__ = ["identity", "translate", "scale", "rotate", "look_at", "perspective", "compose", "radians"]

f32 = np.float32
Vec3 = Sequence[float]

_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
for _name in ("cosf", "sinf", "tanf", "sqrtf"):
    getattr(_libm, _name).restype = ctypes.c_float
    getattr(_libm, _name).argtypes = [ctypes.c_float]


def _libm_f(name: str, x: Union[float, np.float32]) -> np.float32:
    return f32(getattr(_libm, name)(float(x)))


def _vec3(v: Vec3, what: str) -> np.ndarray:
    a = np.asarray(v, dtype=np.float64).reshape(-1)  # JSON numbers are doubles, then float (number_f)
    if a.size != 3:
        raise ValueError(f"{what}: 3 numbers (x, y, z), {a.size} given")
    return a.astype(np.float32)


def _normalize(v: np.ndarray) -> np.ndarray:  # glm::normalize: v * inversesqrt(dot(v, v))
    dot = (v[0] * v[0] + v[1] * v[1]) + v[2] * v[2]
    return v * (f32(1) / _libm_f("sqrtf", dot))


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:  # glm::cross
    return np.array([a[1] * b[2] - b[1] * a[2], a[2] * b[0] - b[2] * a[0], a[0] * b[1] - b[0] * a[1]], dtype=np.float32)


def _dot(a: np.ndarray, b: np.ndarray) -> np.float32:  # glm::dot: (x + y) + z of the products
    t = a * b
    return (t[0] + t[1]) + t[2]


def radians(degrees: float) -> np.float32:
    """glm::radians of a float: how a scene turns "degrees" into radians."""
    return f32(degrees) * f32(0.01745329251994329576923690768489)


def identity() -> np.ndarray:
    return np.eye(4, dtype=np.float32)


def translate(v: Vec3) -> np.ndarray:
    """The scene step {"translate": [x, y, z]}."""
    m = identity()
    m[:3, 3] = _vec3(v, "translate")
    return m


def scale(v: Union[float, Vec3]) -> np.ndarray:
    """The scene step {"scale": [x, y, z]}, or one number for a uniform scale."""
    s = _vec3([v, v, v] if np.ndim(v) == 0 else v, "scale")
    m = identity()
    m[0, 0], m[1, 1], m[2, 2] = s
    return m


_degrees_to_radians = radians  # (rotate's keyword argument `radians` hides the function)


def rotate(axis: Vec3, degrees: Optional[float] = None, *, radians: Optional[float] = None) -> np.ndarray:
    """The scene step {"rotate": {"axis": [x, y, z], "degrees": d}} (or radians=r): counter-clockwise
    looking down the axis (normalized). Give the angle as exactly one of degrees or radians."""
    if (degrees is None) == (radians is None):
        raise ValueError("rotate: give the angle as exactly one of degrees= or radians=")
    angle = _degrees_to_radians(degrees) if degrees is not None else f32(radians)
    c, s = _libm_f("cosf", angle), _libm_f("sinf", angle)
    a = _normalize(_vec3(axis, "rotate axis"))
    temp = (f32(1) - c) * a
    rot = [[c + temp[0] * a[0], temp[0] * a[1] + s * a[2], temp[0] * a[2] - s * a[1]],
           [temp[1] * a[0] - s * a[2], c + temp[1] * a[1], temp[1] * a[2] + s * a[0]],
           [temp[2] * a[0] + s * a[1], temp[2] * a[1] - s * a[0], c + temp[2] * a[2]]]
    m = identity()
    for col in range(3):  # glm::rotate(mat4(1), ...): column col of the identity times rot[col]
        for row in range(3):
            m[row, col] = rot[col][row]
    return m


def look_at(eye: Vec3, center: Vec3, up: Vec3) -> np.ndarray:
    """The scene step {"lookat": {"eye": ..., "center": ..., "up": ...}}: a right-handed view matrix."""
    e, c, u0 = _vec3(eye, "look_at eye"), _vec3(center, "look_at center"), _vec3(up, "look_at up")
    f = _normalize(c - e)
    s = _normalize(_cross(f, u0))
    u = _cross(s, f)
    m = identity()
    m[0, :3] = s
    m[1, :3] = u
    m[2, :3] = -f
    m[0, 3], m[1, 3], m[2, 3] = -_dot(s, e), -_dot(u, e), _dot(f, e)
    return m


def perspective(fovy: float, aspect: float, near: float, far: float) -> np.ndarray:
    """The scene step {"perspective": {"fovy": degrees, "aspect": a, "near": n, "far": f}}: OpenGL's
    projection, depth to [-1, 1]. A scene's "aspect": "auto" is width / height of the render: pass
    that (as float32(width) / float32(height) for the same float)."""
    fovy_r, a, n, fa = radians(fovy), f32(aspect), f32(near), f32(far)
    if not (0 < float(fovy) < 180):
        raise ValueError("perspective: the field of view is in degrees, between 0 and 180 (exclusive)")
    if not (n > 0 and fa > n and a > 0):
        raise ValueError("perspective: needs 0 < near < far and a positive aspect ratio")
    tan_half = _libm_f("tanf", fovy_r / f32(2))
    m = np.zeros((4, 4), dtype=np.float32)
    m[0, 0] = f32(1) / (a * tan_half)
    m[1, 1] = f32(1) / tan_half
    m[2, 2] = -(fa + n) / (fa - n)
    m[3, 2] = -f32(1)
    m[2, 3] = -(f32(2) * fa * n) / (fa - n)
    return m


def _glm_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a * b as GLM computes it: column i of the result is ((a0 b0i + a1 b1i) + a2 b2i) + a3 b3i."""
    out = np.empty((4, 4), dtype=np.float32)
    for i in range(4):
        out[:, i] = ((a[:, 0] * b[0, i] + a[:, 1] * b[1, i]) + a[:, 2] * b[2, i]) + a[:, 3] * b[3, i]
    return out


def compose(*steps: np.ndarray) -> np.ndarray:
    """steps[0] * steps[1] * ...: a scene's array of matrix steps (the last is applied first to a vertex)."""
    if not steps:
        return identity()
    m = np.asarray(steps[0], dtype=np.float32).reshape(4, 4)
    for s in steps[1:]:
        m = _glm_product(m, np.asarray(s, dtype=np.float32).reshape(4, 4))
    return m
