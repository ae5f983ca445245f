"""The meshes of scene files (docs/scene.md, "Geometry"): the same floats as the C++ library makes
(smash::make_sphere, make_plane in libsmash/src/pipeline/geometry.cpp; the quad, cube and torus of
libsmash/src/scene/scene.cpp), computed with Python's libm-backed math. A scene's OBJ meshes are read
by the library only (Context.render_scene).

    make_sphere(slices, stacks)       {"sphere": {"slices": 32, "stacks": 16}}
    make_plane(n)                     {"plane": {"n": 1}}
    make_quad((u0, v0, u1, v1))       {"quad": {"uv": [0, 0, 1, 1]}}
    make_cube()                       {"cube": {}}
    make_torus(major, minor, slices, stacks)   {"torus": {...}}

Mesh.array(name) gives the array a scene's "inputs" entry names ("position", "normal", "tangent",
"bitangent", "uv"), so a draw takes the same arrays as the scene:
    ctx.draw_elements("triangles", [m.array(n) for n in ("uv", "normal", "position")], m.indices)
"""

from __future__ import annotations

import math
from typing import NamedTuple, Sequence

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

    @property
    def bitangents(self) -> np.ndarray:
        """normal x tangent at every vertex, in float32 (smash::fill_bitangents; a scene's "bitangent")."""
        a, b = self.normals, self.tangents
        return np.stack([a[:, 1] * b[:, 2] - a[:, 2] * b[:, 1], a[:, 2] * b[:, 0] - a[:, 0] * b[:, 2],
                         a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]], axis=1).astype(np.float32)

    def array(self, name: str) -> np.ndarray:
        """The array a scene's "inputs" entry `name` reads: position, normal, tangent, bitangent or uv."""
        arrays = {"position": "positions", "normal": "normals", "tangent": "tangents", "uv": "uvs",
                  "bitangent": "bitangents"}
        if name not in arrays:
            raise ValueError(f"'{name}' is not a mesh array; use one of {', '.join(arrays)}")
        return getattr(self, arrays[name])


def _grid_triangles(columns: int, rows: int, poles: bool = False) -> np.ndarray:
    """Two triangles (a, c, b) and (b, c, d) per cell of a row-major grid of
    (columns + 1) x (rows + 1) vertices, as scene.cpp's meshes order them; with
    `poles`, the first row's (a, c, b) and the last row's (b, c, d), which
    collapse to a pole, are left out."""
    row = columns + 1
    idx = []
    for j in range(rows):
        for i in range(columns):
            a = j * row + i
            b, c = a + 1, a + row
            d = c + 1
            if not (poles and j == 0):
                idx += (a, c, b)
            if not (poles and j == rows - 1):
                idx += (b, c, d)
    return np.array(idx, dtype=np.uint32)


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
    p = np.array(pos, dtype=np.float32)
    return Mesh(p, p.copy(), np.array(tan, dtype=np.float32), np.array(uv, dtype=np.float32),
                _grid_triangles(slices, stacks, poles=True))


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
    count = len(pos)
    return Mesh(np.array(pos, dtype=np.float32), np.tile(np.float32([0, 0, 1]), (count, 1)),
                np.tile(np.float32([1, 0, 0]), (count, 1)), np.array(uv, dtype=np.float32),
                _grid_triangles(n, n))


def make_quad(uv: Sequence[float] = (0.0, 0.0, 1.0, 1.0)) -> Mesh:
    """The square [-1, 1]^2 at z = 0 facing +z, uv (u0, v0) at its top-left corner (-1, 1) and (u1, v1)
    at its bottom-right: with identity matrices it covers the whole framebuffer."""
    u0, v0, u1, v1 = (np.float32(x) for x in np.asarray(uv, dtype=np.float64).reshape(4))
    m = make_plane(1)
    uvs = m.uvs.copy()
    uvs[:, 0] = np.where(m.uvs[:, 0] == 0, u0, u1)
    uvs[:, 1] = np.where(m.uvs[:, 1] == 0, v0, v1)
    return m._replace(uvs=uvs)


def make_cube() -> Mesh:
    """The cube [-1, 1]^3: four vertices per face (flat normals), each face's uv (0, 0) at its top-left
    seen from outside, u along the tangent."""
    faces = [((1, 0, 0), (0, 0, -1), (0, 1, 0)), ((-1, 0, 0), (0, 0, 1), (0, 1, 0)),
             ((0, 1, 0), (1, 0, 0), (0, 0, -1)), ((0, -1, 0), (1, 0, 0), (0, 0, 1)),
             ((0, 0, 1), (1, 0, 0), (0, 1, 0)), ((0, 0, -1), (-1, 0, 0), (0, 1, 0))]  # normal, tangent, up
    pos, nrm, tan, uv, idx = [], [], [], [], []
    for n, t, up in faces:
        base = len(pos)
        for v in range(2):
            for u in range(2):
                pos.append([n[k] + t[k] * (2 * u - 1) + up[k] * (1 - 2 * v) for k in range(3)])  # small integers: exact
                nrm.append(n)
                tan.append(t)
                uv.append((u, v))
        a, b, c, d = base, base + 1, base + 2, base + 3
        idx += (a, c, b, b, c, d)
    f = np.float32
    return Mesh(np.array(pos, f), np.array(nrm, f), np.array(tan, f), np.array(uv, f), np.array(idx, np.uint32))


def make_torus(major: float = 1.0, minor: float = 0.25, slices: int = 32, stacks: int = 16) -> Mesh:
    """A torus around the y axis: tube centre radius `major`, tube radius `minor` (0 < minor < major);
    `slices` around the y axis (u), `stacks` around the tube (v, from the outer equator, down first)."""
    if not (0 < minor < major):
        raise ValueError("make_torus: needs 0 < minor < major")
    if slices < 3 or stacks < 3 or slices > 4096 or stacks > 4096:
        raise ValueError("make_torus: slices and stacks 3..4096")
    pi = math.pi
    pos, nrm, tan, uv = [], [], [], []
    for j in range(stacks + 1):
        v = j / stacks
        theta = v * 2 * pi
        for i in range(slices + 1):
            u = i / slices
            phi = u * 2 * pi
            rx, rz = math.sin(phi), math.cos(phi)
            nx, ny, nz = math.cos(theta) * rx, -math.sin(theta), math.cos(theta) * rz
            ring = major + minor * math.cos(theta)
            pos.append((ring * rx, minor * ny, ring * rz))
            nrm.append((nx, ny, nz))
            tan.append((math.cos(phi), 0.0, -math.sin(phi)))
            uv.append((u, v))
    f = np.float32
    return Mesh(np.array(pos, f), np.array(nrm, f), np.array(tan, f), np.array(uv, f), _grid_triangles(slices, stacks))
