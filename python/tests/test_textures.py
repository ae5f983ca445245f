"""Textures from numpy arrays and files, and back."""

import numpy as np
import pytest

import smash


def test_uint8_round_trip():
    rng = np.random.default_rng(1)
    a = rng.integers(0, 256, size=(5, 7, 3), dtype=np.uint8)
    with smash.Texture(a) as t:
        i = t.info()
        assert (i["width"], i["height"], i["depth"], i["channels"]) == (7, 5, 1, 3)
        assert i["format"] == smash.TexelFormat.U8 and i["target"] == smash.TextureTarget.TEX2D
        assert t.shape == (5, 7, 3)
        np.testing.assert_array_equal(t.read(np.uint8), a)
        np.testing.assert_array_equal(t.read(), (a / np.float32(255)).astype(np.float32))
        b = a[::-1].copy()
        t.write(b)
        np.testing.assert_array_equal(t.read(np.uint8), b)


def test_float_and_uint16_round_trip():
    f = np.linspace(-2, 3, 4 * 3 * 2, dtype=np.float32).reshape(4, 3, 2)
    with smash.Texture(f) as t:
        assert t.info()["format"] == smash.TexelFormat.F32
        np.testing.assert_array_equal(t.read(), f)
    u = np.arange(0, 65536, 4097, dtype=np.uint16).reshape(4, 4)
    with smash.Texture(u) as t:
        assert t.info()["format"] == smash.TexelFormat.U16 and t.shape == (4, 4, 1)
        np.testing.assert_array_equal(t.read(np.uint16)[..., 0], u)
    with smash.Texture(np.full((2, 2, 4), 0.25, np.float32), format="u8") as t:  # quantized
        assert t.info()["format"] == smash.TexelFormat.U8
        assert t.read(np.uint8)[0, 0, 0] == 64


def test_other_targets():
    with smash.Texture(np.zeros((8, 4), np.float32), target="1d") as t:
        assert t.info()["target"] == smash.TextureTarget.TEX1D and t.shape == (8, 4)
    with smash.Texture(np.zeros((6, 4, 4, 3), np.uint8), target="cube") as t:
        assert t.info()["depth"] == 6
    with pytest.raises(smash.InvalidArgumentError, match="square"):
        smash.Texture(np.zeros((6, 4, 5, 3), np.uint8), target="cube")
    with pytest.raises(smash.InvalidArgumentError, match="shape"):
        smash.Texture(np.zeros((2, 2, 2, 2, 2), np.uint8))
    with pytest.raises(smash.InvalidArgumentError, match="1 to 4 channels"):
        smash.Texture(np.zeros((2, 2, 5), np.uint8))
    with pytest.raises(smash.InvalidArgumentError, match="dtype"):
        smash.Texture(np.zeros((2, 2), np.int64))


def test_file_round_trip(tmp_path):
    a = np.random.default_rng(2).integers(0, 256, size=(6, 9, 4), dtype=np.uint8)
    with smash.Texture(a) as t:
        t.save(tmp_path / "t.png")
    with smash.Texture.load(tmp_path / "t.png") as back:
        np.testing.assert_array_equal(back.read(np.uint8), a)


def test_bind_arrays_paths_and_samplers(artifacts, tmp_path):
    with smash.Context() as ctx:
        ctx.load(artifacts / "phong.smb")
        kd = ctx.bind_texture("phong_kd", np.zeros((4, 4, 3), np.uint8), mag="nearest", wrap=("clamp", "mirror", 0))
        assert isinstance(kd, smash.Texture)
        kd.save(tmp_path / "kd.png")
        ctx.bind_texture("phong_ks", tmp_path / "kd.png")
        ctx.bind_texture("phong_ks", kd, mip="linear")
        with pytest.raises(smash.UnknownNameError, match="'phong_kd', 'phong_ks'"):
            ctx.bind_texture("nope", kd)
        with pytest.raises(smash.InvalidArgumentError, match="1D texture was given"):
            ctx.bind_texture("phong_kd", smash.Texture(np.zeros((4, 3), np.float32), target="1d"))
        with pytest.raises(smash.InvalidArgumentError, match="wrap"):
            ctx.bind_texture("phong_kd", kd, wrap=("clamp", "clamp"))
