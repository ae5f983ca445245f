"""The Phong sphere through the Python package: the same bytes as the C++ example."""

import subprocess
from pathlib import Path

import numpy as np
import pytest

import render_phong
import smash
from smash.geometry import make_sphere


def render(artifacts, size, threads=1, **kw):
    ctx = smash.Context(threads=threads, **kw)
    ctx.load(artifacts / "phong.smb", artifacts / "phong.json")
    render_phong.render(ctx, size)
    return ctx


def test_png_is_the_cpp_examples_bytes(artifacts, phong_sphere, tmp_path):
    size = 128
    subprocess.run([phong_sphere, str(artifacts / "phong.smb"), str(tmp_path / "cpp.png"), str(size), "2"],
                   check=True, capture_output=True)
    with render(artifacts, size) as ctx:
        ctx.write_image(tmp_path / "py.png")
        pixels = ctx.framebuffer()
    assert (tmp_path / "py.png").read_bytes() == (tmp_path / "cpp.png").read_bytes()
    # The framebuffer's bytes are the PNG's pixels (decoded by the library).
    with smash.Texture.load(tmp_path / "cpp.png") as png:
        assert png.info()["channels"] == 3
        np.testing.assert_array_equal(png.read(np.uint8), pixels[..., :3])


def test_framebuffer_arrays(artifacts):
    with render(artifacts, 64) as ctx:
        rgba8 = ctx.framebuffer()
        rgbaf = ctx.framebuffer_float()
        assert ctx.framebuffer_size == (64, 64)
    assert rgba8.shape == (64, 64, 4) and rgba8.dtype == np.uint8
    assert rgbaf.shape == (64, 64, 4) and rgbaf.dtype == np.float32
    expect = np.floor(np.clip(np.nan_to_num(rgbaf), 0, 1) * np.float32(255) + np.float32(0.5)).astype(np.uint8)
    np.testing.assert_array_equal(rgba8, expect)
    # The background is the clear color; the sphere is lit.
    np.testing.assert_array_equal(rgba8[0, 0], [26, 26, 38, 255])
    assert rgba8[32, 32, 0] > 60


def test_thread_counts_and_arrays_give_the_same_image(artifacts):
    with render(artifacts, 96, threads=1) as a, render(artifacts, 96, threads=3) as b:
        np.testing.assert_array_equal(a.framebuffer(), b.framebuffer())
        one = a.framebuffer()
    # draw_arrays over the expanded triangles: the same image.
    s = make_sphere(64, 32)
    with smash.Context() as ctx:
        ctx.load(artifacts / "phong.smb")
        render_phong.setup(ctx, 96)
        ctx.draw_arrays(smash.Primitive.TRIANGLES, [s.uvs[s.indices], s.normals[s.indices], s.positions[s.indices]])
        np.testing.assert_array_equal(ctx.framebuffer(), one)


def test_attributes_and_textures_listed(artifacts):
    with smash.Context() as ctx:
        ctx.load(artifacts / "phong.smb")
        attrs = ctx.attributes
        assert attrs["modelview"] == {"count": 16, "hidden": False}
        assert attrs["phong_exp"] == {"count": 1, "hidden": False}
        assert attrs["inverse(modelview)"]["hidden"]
        assert ctx.textures == {"phong_kd": {"target": smash.TextureTarget.TEX2D, "channels": 3},
                                "phong_ks": {"target": smash.TextureTarget.TEX2D, "channels": 3}}
        ctx.set_attribute("light_position", np.array([1.5, 2, 3]))
        np.testing.assert_array_equal(ctx.attribute("light_position"), np.float32([1.5, 2, 3]))
        m = np.arange(16, dtype=np.float32).reshape(4, 4)
        m[3] = [0, 0, 0, 1]
        ctx.set_attribute("modelview", m)  # a 4x4 array, row-major
        np.testing.assert_array_equal(ctx.attribute("modelview"), m.reshape(-1))


def test_stats_and_precision(artifacts):
    with render(artifacts, 32, stats=True, precision="reference") as ctx:
        st = ctx.stats()
        assert st["triangles"] == make_sphere(64, 32).triangle_count
        assert st["fragments_written"] > 0
        # Every index of the draw is referenced once, and each distinct one shaded once (the sphere's
        # 65 x 33 vertices but the two no triangle uses); per level the vertex and fragment levels.
        assert st["indices_referenced"] == 3 * st["triangles"]
        assert st["vertices"] == 65 * 33 - 2
        assert len(st["levels"]) == 2
        assert st["levels"][0]["invocations"] == st["vertices"]
        assert st["levels"][0]["instructions"] == st["vertex_instructions"]
        assert st["levels"][1]["invocations"] == st["fragments_shaded"] + st["helper_lanes"]
        assert st["levels"][1]["instructions"] == st["fragment_instructions"]
        assert sum(level["texture_lookups"] for level in st["levels"]) == st["texture_lookups"]
        ctx.set_precision(smash.Precision.HALF)
        ctx.set_threads(2)


def test_library_found():
    # One version number: the repository's VERSION file is the library's and the package's.
    version = (Path(__file__).resolve().parents[2] / "VERSION").read_text().strip()
    assert smash.version() == version
    assert smash.__version__ == version
    assert smash.library_path()


def test_engine_choice_and_stats(artifacts):
    with render(artifacts, 32, stats=True) as auto:
        assert auto.engine is smash.Engine.AUTO
        st = auto.stats()
        # AUTO reports what it picked for each level, never AUTO itself.
        assert st["vertex_engine"] is smash.Engine.INTERPRETER
        assert st["fragment_engine"] is smash.Engine.INTERPRETER
        expected = auto.framebuffer()
    with render(artifacts, 32, engine="interpreter") as ctx:
        assert ctx.engine is smash.Engine.INTERPRETER
        assert ctx.last_engine(0) is smash.Engine.INTERPRETER
        assert np.array_equal(ctx.framebuffer(), expected)


def test_engine_before_a_draw(artifacts):
    with smash.Context() as ctx:
        ctx.load(artifacts / "phong.smb", artifacts / "phong.json")
        assert ctx.last_engine(0) is None and ctx.last_engine(1) is None
        assert ctx.stats()["fragment_engine"] is None
        ctx.engine = smash.Engine.INTERPRETER
        assert ctx.engine is smash.Engine.INTERPRETER
