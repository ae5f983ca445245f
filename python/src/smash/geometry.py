"""Procedural geometry: the same floats as smash::make_sphere and smash::make_plane
(libsmash/src/pipeline/geometry.cpp), computed with Python's libm-backed math."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np


class Mesh(NamedTuple):
    """An indexed triangle mesh: (n, 3) positions, normals, tangents, (n, 2) uvs (float32), uint32 indices."""
    positions: np.ndarray
    normals: np.ndarray
    tangents: np.ndarray
    uvs: np.ndarray
    indices: np.ndarray

    @property
    def vertex_count(self) -> int:
        return int(self.positions.shape[0])

    @property
    def triangle_count(self) -> int:
        return int(self.indices.size // 3)


def make_sphere(slices: int, stacks: int) -> Mesh:
    """A unit sphere at the origin: `slices` around y, `stacks` pole to pole; counter-clockwise outside."""
    if slices < 3 or stacks < 2 or slices > 4096 or stacks > 4096:
        raise ValueError("make_sphere: slices 3..4096 and stacks 2..4096")
    pi = math.pi  # std::numbers::pi
    pos, tan, uv = [], [], []
    for j in range(stacks + 1):
        v = j / stacks
        theta = v * pi  # from +y down
        for i in range(slices + 1):
            u = i / slices
            phi = u * 2 * pi
            pos.append((math.sin(theta) * math.sin(phi), math.cos(theta), math.sin(theta) * math.cos(phi)))
            tan.append((math.cos(phi), 0.0, -math.sin(phi)))
            uv.append((u, v))
    row = slices + 1
    idx = []
    for j in range(stacks):
        for i in range(slices):
            a = j * row + i
            b, c = a + 1, a + row
            d = c + 1
            if j != 0:
                idx += (a, c, b)
            if j != stacks - 1:
                idx += (b, c, d)
    p = np.array(pos, dtype=np.float32)
    return Mesh(p, p.copy(), np.array(tan, dtype=np.float32), np.array(uv, dtype=np.float32),
                np.array(idx, dtype=np.uint32))


def make_plane(n: int) -> Mesh:
    """The square [-1, 1]^2 in the z = 0 plane facing +z, split into n x n cells."""
    if n < 1 or n > 4096:
        raise ValueError("make_plane: n 1..4096")
    f = np.float32
    pos, uv = [], []
    for j in range(n + 1):
        for i in range(n + 1):
            u, v = f(i) / f(n), f(j) / f(n)
            pos.append((f(2) * u - f(1), f(1) - f(2) * v, f(0)))
            uv.append((u, v))
    row = n + 1
    idx = []
    for j in range(n):
        for i in range(n):
            a = j * row + i
            b, c = a + 1, a + row
            d = c + 1
            idx += (a, c, b, b, c, d)
    count = len(pos)
    return Mesh(np.array(pos, dtype=np.float32), np.tile(np.float32([0, 0, 1]), (count, 1)),
                np.tile(np.float32([1, 0, 0]), (count, 1)), np.array(uv, dtype=np.float32),
                np.array(idx, dtype=np.uint32))
