#!/usr/bin/env python3
"""render_phong.py ARTIFACT.smb [MANIFEST.json] OUT.png [--size N] [--threads N]

Renders the Phong sphere of section 5.1 through the Python package, with
exactly the scene of examples/render/phong_scene.h (the C++ example
phong_sphere) and examples/hosts/c/render_phong.c: the same matrices (smash.camera
computes them as GLM does, in float32, with libm's cosf/sinf/tanf), light,
textures and sphere, so the image is the same bytes.
"""

from __future__ import annotations

import argparse
import os
import sys

import numpy as np

try:
    import smash
except ImportError:  # run from a source checkout without PYTHONPATH
    sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "src"))
    import smash
from smash import camera
from smash.geometry import make_sphere


def modelview() -> np.ndarray:
    """glm::translate(0, 0, -3) * glm::rotate(0.4 radians about x), as GLM computes it (smash.camera)."""
    return camera.compose(camera.translate([0, 0, -3]), camera.rotate([1, 0, 0], radians=0.4))


def projection() -> np.ndarray:
    return camera.perspective(45.0, 1.0, 0.5, 10.0)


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
