#!/usr/bin/env python3
"""render_phong.py ARTIFACT.smb [MANIFEST.json] OUT.png [--size N] [--threads N]

Renders the Phong sphere of section 5.1 through the Python package, with
exactly the scene of examples/render/phong_scene.h (the C++ example
phong_sphere) and examples/hosts/c/render_phong.c: the same matrices (as GLM
computes them, in float32, with libm's cosf/sinf/tanf), light, textures and
sphere, so the image is the same bytes.
"""

from __future__ import annotations

import argparse
import ctypes
import ctypes.util
import os
import sys

import numpy as np

try:
    import smash
except ImportError:  # run from a source checkout without PYTHONPATH
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
    import smash
from smash.geometry import make_sphere

f32 = np.float32
_libm = ctypes.CDLL(ctypes.util.find_library("m") or "libm.so.6")
for _name in ("cosf", "sinf", "tanf", "sqrtf"):
    getattr(_libm, _name).restype = ctypes.c_float
    getattr(_libm, _name).argtypes = [ctypes.c_float]


def _libm_f(name: str, x) -> np.float32:
    return f32(getattr(_libm, name)(float(x)))


# ---- GLM's float matrices: m[column][row], GLM's order of operations --------------

def identity():
    return [[f32(1) if c == r else f32(0) for r in range(4)] for c in range(4)]


def translate(m, v):  # glm::translate
    r = [list(col) for col in m]
    r[3] = [m[0][k] * v[0] + m[1][k] * v[1] + m[2][k] * v[2] + m[3][k] for k in range(4)]
    return r


def rotate(m, angle, v):  # glm::rotate
    c, s = _libm_f("cosf", angle), _libm_f("sinf", angle)
    inv = f32(1) / _libm_f("sqrtf", v[0] * v[0] + v[1] * v[1] + v[2] * v[2])  # glm::normalize
    axis = [v[0] * inv, v[1] * inv, v[2] * inv]
    temp = [(f32(1) - c) * a for a in axis]
    rot = [[c + temp[0] * axis[0], temp[0] * axis[1] + s * axis[2], temp[0] * axis[2] - s * axis[1]],
           [temp[1] * axis[0] - s * axis[2], c + temp[1] * axis[1], temp[1] * axis[2] + s * axis[0]],
           [temp[2] * axis[0] + s * axis[1], temp[2] * axis[1] - s * axis[0], c + temp[2] * axis[2]]]
    r = [[m[0][k] * rot[i][0] + m[1][k] * rot[i][1] + m[2][k] * rot[i][2] for k in range(4)] for i in range(3)]
    r.append(list(m[3]))
    return r


def perspective(fovy, aspect, znear, zfar):  # glm::perspective (RH, clip z -1..1)
    tan_half = _libm_f("tanf", fovy / f32(2))
    r = [[f32(0)] * 4 for _ in range(4)]
    r[0][0] = f32(1) / (aspect * tan_half)
    r[1][1] = f32(1) / tan_half
    r[2][2] = -(zfar + znear) / (zfar - znear)
    r[2][3] = -f32(1)
    r[3][2] = -(f32(2) * zfar * znear) / (zfar - znear)
    return r


def mul(a, b):  # glm's mat4 * mat4
    return [[a[0][k] * b[i][0] + a[1][k] * b[i][1] + a[2][k] * b[i][2] + a[3][k] * b[i][3] for k in range(4)]
            for i in range(4)]


def rows(m) -> np.ndarray:
    """Row-major values, as set_attribute takes them."""
    return np.array([[m[c][r] for c in range(4)] for r in range(4)], dtype=np.float32)


def radians(degrees):  # glm::radians(float)
    return f32(degrees) * f32(0.01745329251994329576923690768489)


def modelview() -> np.ndarray:
    return rows(mul(translate(identity(), [f32(0), f32(0), f32(-3)]),
                    rotate(identity(), f32(0.4), [f32(1), f32(0), f32(0)])))


def projection() -> np.ndarray:
    return rows(perspective(radians(45.0), f32(1), f32(0.5), f32(10)))


# ---- the scene of phong_scene.h -----------------------------------------------------

def checkerboard(size: int = 256, squares: int = 16) -> np.ndarray:
    """(size, size, 3) float32 texels, to be stored as u8."""
    y, x = np.mgrid[0:size, 0:size]
    odd = ((x * squares // size) + (y * squares // size)) % 2 == 1
    out = np.empty((size, size, 3), dtype=np.float32)
    out[...] = np.float32([0.9, 0.85, 0.7])
    out[odd] = np.float32([0.8, 0.25, 0.15])
    return out


def setup(ctx: "smash.Context", size: int) -> None:
    ctx.set_framebuffer(size, size)
    ctx.set_depth_test("less")
    ctx.set_cull("back")
    ctx.clear((0.1, 0.1, 0.15, 1.0))
    ctx.set_attribute("modelview", modelview())
    ctx.set_attribute("perspective", projection())
    ctx.set_attribute("light_position", [3, 3, 0])
    ctx.set_attribute("light_color", [18, 18, 18])
    ctx.set_attribute("phong_exp", [32])
    ctx.bind_texture("phong_kd", checkerboard(256, 16), format="u8")
    ctx.bind_texture("phong_ks", np.full((1, 1, 3), 0.5, dtype=np.float32), format="u8")


def render(ctx: "smash.Context", size: int, slices: int = 64, stacks: int = 32) -> None:
    setup(ctx, size)
    s = make_sphere(slices, stacks)
    ctx.draw_elements("triangles", [s.uvs, s.normals, s.positions], s.indices)  # ui, nm, pm


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("smb")
    p.add_argument("paths", nargs="+", metavar="[MANIFEST.json] OUT.png")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--threads", type=int, default=0)
    a = p.parse_args(argv)
    if len(a.paths) > 2:
        p.error("give at most a manifest and an output path")
    manifest = a.paths[0] if len(a.paths) == 2 else None
    out = a.paths[-1]
    try:
        with smash.Context(threads=a.threads) as ctx:
            ctx.load(a.smb, manifest)
            render(ctx, a.size)
            ctx.write_image(out)
    except smash.Error as e:
        print(f"render_phong.py: error: {e}", file=sys.stderr)
        return 1
    print(f"{out}: {a.size}x{a.size}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
