"""Scenes through the package (Context.render_scene, the C ABI's smash_render_scene), and the camera
and mesh helpers checked against them: a scene rendered by the library and the same scene drawn by
hand with smash.camera and smash.geometry give the same bytes."""

import inspect
import json
import typing

import numpy as np
import pytest

import smash
from smash import camera, geometry

SIZE = 48
CLEAR = [0.1, 0.1, 0.15, 1]


def write_scene(folder, artifacts, geometry_list, **extra):
    scene = {
        "artifact": str(artifacts / "phong.smb"),
        "attributes": {
            "modelview": [{"lookat": {"eye": [0.5, 1.5, 4], "center": [0, 0, 0], "up": [0, 1, 0]}},
                          {"rotate": {"axis": [0, 1, 0], "degrees": 30}}, {"scale": 0.8},
                          {"translate": [0.1, 0, 0]}],
            "perspective": {"perspective": {"fovy": 50, "aspect": "auto", "near": 0.5, "far": 20}},
            "light_position": [3, 3, 0], "light_color": [18, 18, 18], "phong_exp": 32,
        },
        "textures": {"phong_kd": {"constant": [0.8, 0.3, 0.2]}, "phong_ks": {"constant": [0.5, 0.5, 0.5]}},
        "geometry": geometry_list,
        "inputs": ["uv", "normal", "position"],
        "resolution": [SIZE, SIZE],
        "clear": CLEAR,
        "depth_test": "less",
        "cull": "back",
    }
    scene.update(extra)
    path = folder / "scene.json"
    path.write_text(json.dumps(scene))
    return path


def by_hand(artifacts, meshes):
    """The scene of write_scene, drawn with the package's helpers."""
    with smash.Context() as ctx:
        ctx.load(artifacts / "phong.smb")
        ctx.set_framebuffer(SIZE, SIZE)
        ctx.set_depth_test("less")
        ctx.set_cull("back")
        ctx.clear(CLEAR)
        ctx.set_attribute("modelview", camera.compose(
            camera.look_at(eye=(0.5, 1.5, 4), center=(0, 0, 0), up=(0, 1, 0)),
            camera.rotate((0, 1, 0), degrees=30), camera.scale(0.8), camera.translate((0.1, 0, 0))))
        ctx.set_attribute("perspective", camera.perspective(50, np.float32(SIZE) / np.float32(SIZE), 0.5, 20))
        ctx.set_attribute("light_position", [3, 3, 0])
        ctx.set_attribute("light_color", [18, 18, 18])
        ctx.set_attribute("phong_exp", 32)
        ctx.bind_texture("phong_kd", np.float32([[[0.8, 0.3, 0.2]]]), format="u8")
        ctx.bind_texture("phong_ks", np.float32([[[0.5, 0.5, 0.5]]]), format="u8")
        for m in meshes:
            ctx.draw_elements("triangles", [m.array(n) for n in ("uv", "normal", "position")], m.indices)
        return ctx.framebuffer()


SHAPES = [
    ([{"torus": {"major": 1, "minor": 0.3, "slices": 24, "stacks": 12}}, {"cube": {}}],
     lambda: [geometry.make_torus(1, 0.3, 24, 12), geometry.make_cube()]),
    ([{"sphere": {"slices": 20, "stacks": 10}}, {"quad": {"uv": [0.2, 0.1, 0.9, 0.7]}}, {"plane": {"n": 3}}],
     lambda: [geometry.make_sphere(20, 10), geometry.make_quad((0.2, 0.1, 0.9, 0.7)), geometry.make_plane(3)]),
]


@pytest.mark.parametrize("shapes,meshes", SHAPES, ids=["torus+cube", "sphere+quad+plane"])
def test_scene_is_the_helpers_bytes(artifacts, tmp_path, shapes, meshes):
    scene = write_scene(tmp_path, artifacts, shapes)
    with smash.Context() as ctx:
        rendered = ctx.render_scene(scene)
    assert rendered.shape == (SIZE, SIZE, 4)
    clear = np.rint(np.float32(CLEAR) * 255).astype(np.uint8)
    assert (rendered != clear).any(axis=2).sum() > SIZE * SIZE // 10, "the scene drew almost nothing"
    np.testing.assert_array_equal(by_hand(artifacts, meshes()), rendered)


def test_scene_size_and_file(artifacts, tmp_path):
    scene = write_scene(tmp_path, artifacts, [{"cube": {}}])
    with smash.Context() as ctx:
        assert ctx.render_scene(scene, size=(20, 10)).shape == (10, 20, 4)
        ctx.render_scene_to_file(scene)  # no "output": the scene with .png, as shc render writes it
        with smash.Texture.load(tmp_path / "scene.png") as png:
            assert png.shape == (SIZE, SIZE, 3)
            np.testing.assert_array_equal(png.read(np.uint8), ctx.framebuffer()[..., :3])
        ctx.render_scene_to_file(scene, tmp_path / "named.png")
        assert (tmp_path / "named.png").read_bytes() == (tmp_path / "scene.png").read_bytes()


def test_scene_errors_name_the_json_path(artifacts, tmp_path):
    scene = write_scene(tmp_path, artifacts, [{"cube": {}}], cul="back")
    with smash.Context() as ctx:
        with pytest.raises(smash.FormatError) as e:
            ctx.render_scene(scene)
        assert "scene.json: /cul: unknown key 'cul'" in e.value.message
        assert "smash_" not in e.value.message
        with pytest.raises(smash.SmashIOError):
            ctx.render_scene(tmp_path / "missing.json")
        outside = write_scene(tmp_path, artifacts, [{"cube": {}}], output="../outside.png")
        with pytest.raises(smash.FormatError) as e:
            ctx.render_scene_to_file(outside)
        assert "/output" in e.value.message and not (tmp_path.parent / "outside.png").exists()
        with pytest.raises(smash.InvalidArgumentError):
            ctx.render_scene(outside, size=(0, 5))


def test_camera_matches_the_phong_example():
    # render_phong's matrices were written out by hand before smash.camera existed (the C host still
    # does so); these are the values both give: 1 / tan(22.5 degrees) and the x rotation by 0.4.
    p = camera.perspective(45, 1, 0.5, 10)
    assert p[0, 0] == p[1, 1] == np.float32(2.4142134)
    assert p[3, 2] == -1 and p[2, 3] == np.float32(-(2 * 10 * 0.5) / 9.5)
    m = camera.compose(camera.translate([0, 0, -3]), camera.rotate([1, 0, 0], radians=0.4))
    assert abs(m[1, 1] - np.cos(0.4)) < 1e-7 and m[2, 1] == -m[1, 2] and m[2, 3] == -3
    with pytest.raises(ValueError):
        camera.rotate([0, 1, 0])  # no angle


def test_context_uses_every_core_by_default():
    assert inspect.signature(smash.Context).parameters["threads"].default == 0  # as shc's --threads


def test_enum_arguments_are_typed_with_the_enums():
    assert typing.get_type_hints(smash.Context.set_cull)["cull"] == typing.Union[smash.Cull, str]
    assert typing.get_type_hints(smash.Context.__init__)["precision"] == typing.Union[smash.Precision, str]
