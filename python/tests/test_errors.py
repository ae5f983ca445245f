"""Failures raise smash.Error subclasses with the status and the library's message,
and leave the context usable."""

import os
import subprocess
import threading

import numpy as np
import pytest

import render_phong
import smash
from smash.geometry import make_sphere


@pytest.fixture
def ctx(artifacts):
    with smash.Context() as c:
        c.load(artifacts / "phong.smb", artifacts / "phong.json")
        yield c


def assert_usable(ctx):
    ctx.set_attribute("phong_exp", [8])
    assert ctx.attribute("phong_exp")[0] == 8


def test_unknown_attribute(ctx):
    with pytest.raises(smash.UnknownNameError) as e:
        ctx.set_attribute("no_such", [1])
    assert e.value.status == smash.Status.UNKNOWN_NAME
    assert "'no_such'" in e.value.message
    # Worded for Python: no C function in front; the library's own text keeps it.
    assert not e.value.message.startswith("smash_") and "smash_" not in e.value.message
    assert e.value.c_message.startswith("smash_set_attribute: ")
    assert "'light_color'" in e.value.message  # names what exists
    assert isinstance(e.value, smash.Error)
    with pytest.raises(smash.UnknownNameError):
        ctx.attribute("no_such")
    assert_usable(ctx)


def test_wrong_count(ctx):
    with pytest.raises(smash.InvalidArgumentError) as e:
        ctx.set_attribute("light_color", [1, 2])
    assert "'light_color' takes 3 values; 2 given" in e.value.message
    assert isinstance(e.value, ValueError)
    with pytest.raises(smash.InvalidArgumentError, match="hidden"):
        ctx.set_attribute("inverse(modelview)", np.eye(4))
    with pytest.raises(smash.InvalidArgumentError):
        ctx.set_attribute("light_color", "abc")
    assert_usable(ctx)


def test_bad_paths(ctx, artifacts, tmp_path):
    with pytest.raises(smash.SmashIOError) as e:
        ctx.load(tmp_path / "missing.smb")
    assert "missing.smb" in e.value.message
    assert isinstance(e.value, OSError)
    with pytest.raises(smash.SmashIOError):
        ctx.load(artifacts / "phong.smb", tmp_path / "missing.json")
    with pytest.raises(smash.SmashIOError, match="does not exist"):
        smash.Texture.load(tmp_path / "missing.png")
    with pytest.raises(smash.SmashIOError):
        ctx.bind_texture("phong_kd", tmp_path / "missing.png")
    (tmp_path / "junk.png").write_bytes(b"not a png")
    with pytest.raises(smash.FormatError, match="junk.png"):
        smash.Texture.load(tmp_path / "junk.png")
    (tmp_path / "junk.smb").write_bytes(b"not an smb")
    with pytest.raises(smash.FormatError):
        ctx.load(tmp_path / "junk.smb")
    with pytest.raises(smash.SmashIOError):
        render_phong.render(ctx, 8)
        ctx.write_image(tmp_path / "no" / "such" / "dir.png")
    assert_usable(ctx)


def test_mismatched_manifest(ctx, artifacts):
    with pytest.raises(smash.MismatchError) as e:
        ctx.load(artifacts / "phong.smb", artifacts / "julia.json")
    assert e.value.status == smash.Status.MISMATCH
    assert "manifest-hash-mismatch" in e.value.message and "julia.json" in e.value.message
    assert_usable(ctx)  # phong is still bound


def test_missing_state():
    with smash.Context() as c:
        with pytest.raises(smash.StateError, match=r"call Context\.load\(\) first"):  # Python's name of smash_load
            c.set_attribute("phong_exp", [1])
        with pytest.raises(smash.StateError, match="no program"):
            c.draw_elements("triangles", [np.zeros((3, 2)), np.zeros((3, 3)), np.zeros((3, 3))], [0, 1, 2])
        with pytest.raises(smash.StateError, match="no framebuffer"):
            c.framebuffer()


def test_draw_errors(ctx):
    ctx.set_framebuffer(8, 8)
    tri = np.float32([[-1, -1, 0], [1, -1, 0], [0, 1, 0]])  # covers the middle of the screen
    arrays = [np.zeros((3, 2)), np.float32([[0, 0, 1]] * 3), tri]
    ctx.set_attribute("modelview", np.float32([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, -2], [0, 0, 0, 1]]))
    ctx.set_attribute("perspective", render_phong.projection())
    with pytest.raises(smash.StateError, match="no texture bound"):
        ctx.draw_elements("triangles", arrays, [0, 1, 2])
    with pytest.raises(smash.InvalidArgumentError, match="2 parameter arrays"):
        ctx.draw_elements("triangles", arrays[:2], [0, 1, 2])
    with pytest.raises(smash.InvalidArgumentError, match="indices"):
        ctx.draw_elements("triangles", arrays, [0, 1, 3])
    with pytest.raises(smash.InvalidArgumentError, match="not one of"):
        ctx.draw_elements("quads", arrays, [0, 1, 2])
    render_phong.render(ctx, 16)  # still draws


def test_closed_handles(artifacts):
    c = smash.Context()
    c.close()
    c.close()  # twice is fine
    with pytest.raises(smash.InvalidHandleError):
        c.load(artifacts / "phong.smb")
    t = smash.Texture(np.zeros((2, 2, 3), np.uint8))
    t.close()
    with pytest.raises(smash.InvalidHandleError):
        t.read()


def test_bad_options():
    with pytest.raises(smash.InvalidArgumentError, match="precision"):
        smash.Context(precision="quad")
    with pytest.raises(smash.InvalidArgumentError):
        smash.Context(instruction_budget=0)


def test_limits(artifacts):
    names = smash.limit_names()
    assert names[0] == "max_file_bytes" and "max_instructions" in names and len(names) == 9
    with smash.Context() as c:
        assert c.limits["max_file_bytes"] == 64 << 20  # the documented default
        size = (artifacts / "phong.smb").stat().st_size
        c.set_limit("max_file_bytes", size - 1)
        assert c.limit("max_file_bytes") == size - 1
        with pytest.raises(smash.FormatError) as e:
            c.load(artifacts / "phong.smb")
        assert f"the limit is {size - 1} [limit-exceeded]" in e.value.message
        assert "raise max_file_bytes with Context.set_limit()" in e.value.message  # Python's name of smash_set_limit
        c.set_limit("max_file_bytes", size)
        c.load(artifacts / "phong.smb")  # raised again: loads
        with pytest.raises(smash.UnknownNameError) as e:
            c.set_limit("max_instruction", 10)
        assert "unknown limit 'max_instruction'; the limits are max_file_bytes" in e.value.message
        with pytest.raises(smash.UnknownNameError):
            c.limit("bogus")
        with pytest.raises(smash.InvalidArgumentError, match="from 1 to 4294967295"):
            c.set_limit("max_temps", 0)
        for bad in (-1, 1 << 64, 2.5, "10"):
            with pytest.raises(smash.InvalidArgumentError):
                c.set_limit("max_temps", bad)
        assert c.limit("max_temps") == 4096  # unchanged by the failures
        assert_usable_after_load(c, artifacts)


def assert_usable_after_load(ctx, artifacts):
    ctx.load(artifacts / "phong.smb", artifacts / "phong.json")
    assert_usable(ctx)


def test_native_engine_is_unavailable_and_draws_nothing(ctx):
    ctx.set_engine("native")  # a valid choice: the draw that needs native code fails
    assert ctx.engine is smash.Engine.NATIVE
    render_phong.setup(ctx, 16)
    ctx.clear([1, 0, 0, 1])
    before = ctx.framebuffer()
    s = make_sphere(8, 4)
    with pytest.raises(smash.StateError, match=r"no trusted native code for program .* level 0") as e:
        ctx.draw_elements("triangles", [s.uvs, s.normals, s.positions], s.indices)
    assert "'auto' or 'interpreter'" in e.value.message
    assert np.array_equal(ctx.framebuffer(), before)
    assert ctx.last_engine(0) is None
    ctx.set_engine(smash.Engine.AUTO)
    render_phong.render(ctx, 16)
    assert ctx.last_engine(1) is smash.Engine.INTERPRETER


def test_native_object_named_by_the_host_gives_the_interpreters_bytes(ctx, artifacts, tmp_path):
    """shc native -o writes an object; set_native_object names it; the native engine runs it and renders the
    interpreter's bytes (docs/native.md)."""
    shc = os.environ.get("SMASH_SHC")
    if not shc:
        pytest.skip("no shc: set SMASH_SHC")
    obj = tmp_path / "phong.so"
    subprocess.run([shc, "native", str(artifacts / "phong.smb"), "--isa", "host", "-o", str(obj)], check=True,
                   capture_output=True)
    images = {}
    for engine in ("interpreter", "native"):
        c = smash.Context(engine=engine)
        c.load(artifacts / "phong.smb", artifacts / "phong.json")
        if engine == "native":
            c.set_native_object(str(obj))
        render_phong.render(c, 32)
        assert c.last_engine(1) is smash.Engine[engine.upper()]
        images[engine] = c.framebuffer()
    assert np.array_equal(images["interpreter"].view(np.uint32), images["native"].view(np.uint32))
    # Another program's object is refused by the draw.
    julia_obj = tmp_path / "julia.so"
    subprocess.run([shc, "native", str(artifacts / "julia.smb"), "--isa", "host", "-o", str(julia_obj)], check=True,
                   capture_output=True)
    c = smash.Context(engine="native")
    c.load(artifacts / "phong.smb", artifacts / "phong.json")
    c.set_native_object(str(julia_obj))
    with pytest.raises(smash.StateError, match="holds the native code of another program"):
        render_phong.render(c, 16)


def test_bad_engine():
    with pytest.raises(smash.InvalidArgumentError, match="engine: 'gpu' is not one of auto, interpreter, native"):
        smash.Context(engine="gpu")
    with smash.Context() as c:
        with pytest.raises(smash.InvalidArgumentError, match="engine"):
            c.set_engine(7)
        assert c.engine is smash.Engine.AUTO


def test_files_that_are_not_files(ctx, tmp_path):
    # A FIFO or a device is refused at once (issue 23), never read.
    fifo = tmp_path / "fifo.smb"
    os.mkfifo(fifo)
    with pytest.raises(smash.SmashIOError, match=r"FIFO.*\[file-not-regular\]"):
        ctx.load(fifo)
    with pytest.raises(smash.FormatError, match=r"\[file-not-regular\]"):
        smash.Texture.load("/dev/zero")
    assert_usable(ctx)


def test_overlapping_calls_on_one_context_raise_busy(artifacts):
    # While one thread draws, another thread's call on the same Context raises
    # BusyError with its own message (issue 23). No timing: the drawing thread
    # draws until the other has been refused once.
    with smash.Context() as c:
        c.load(artifacts / "phong.smb", artifacts / "phong.json")
        render_phong.render(c, 64)
        s = make_sphere(64, 32)
        refused = []
        drawing = threading.Event()
        done = threading.Event()

        def other():
            while not done.is_set():
                if not drawing.wait(0.01):  # call only while a draw is under way
                    continue
                try:
                    c.set_cull("back")
                except smash.BusyError as e:
                    refused.append(e)
                    return

        t = threading.Thread(target=other)
        t.start()
        for _ in range(2000):
            if refused:
                break
            drawing.set()
            try:
                c.draw_elements("triangles", [s.uvs, s.normals, s.positions], s.indices)
            except smash.BusyError:
                pass  # the other thread's short call was in progress: nothing drawn
            finally:
                drawing.clear()
        done.set()
        t.join()
        assert refused, "never refused"
        e = refused[0]
        assert e.status == smash.Status.BUSY
        assert e.message.startswith("the context is in use by another thread")
        assert e.c_message.startswith("smash_set_cull: the context is in use by another thread")
        assert_usable(c)
