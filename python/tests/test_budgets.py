"""Budgets, progress and cancelling through the Python package (docs/limits.md)."""

import numpy as np
import pytest

import render_phong
import smash
from smash.geometry import make_sphere


def phong(artifacts, size=64, threads=1):
    ctx = smash.Context(threads=threads)
    ctx.load(artifacts / "phong.smb", artifacts / "phong.json")
    render_phong.setup(ctx, size)
    return ctx


def draw(ctx, **kw):
    s = make_sphere(32, 16)
    ctx.draw_elements(smash.Primitive.TRIANGLES, [s.uvs, s.normals, s.positions], s.indices, **kw)


def test_budgets_by_name():
    with smash.Context() as ctx:
        assert smash.budget_names() == ("memory_bytes", "draw_instructions")
        assert ctx.budgets == {"memory_bytes": 4 << 30, "draw_instructions": 1 << 36}
        ctx.set_budget("memory_bytes", 1 << 20)
        assert ctx.budget("memory_bytes") == 1 << 20
        with pytest.raises(smash.UnknownNameError, match="memory_bytes, draw_instructions"):
            ctx.set_budget("memory", 5)
        with pytest.raises(smash.InvalidArgumentError, match="outside 1.."):
            ctx.set_budget("memory_bytes", 0)
        # Over the budget: the error names it and by how much.
        with pytest.raises(smash.BudgetError, match=r"set_framebuffer: 512x512 .* over the memory budget"):
            ctx.set_framebuffer(512, 512)
        ctx.set_framebuffer(128, 128)  # 256 KiB fits


def test_draw_instruction_budget(artifacts):
    with phong(artifacts) as ctx:
        ctx.set_budget("draw_instructions", 1000)
        with pytest.raises(smash.BudgetError, match="draw_instructions"):
            draw(ctx)
        ctx.set_budget("draw_instructions", 1 << 36)
        draw(ctx)


@pytest.mark.parametrize("threads", [1, 3])
def test_progress_and_cancel(artifacts, threads):
    with phong(artifacts, threads=threads) as ctx:
        calls = []
        draw(ctx, progress=lambda done, total: calls.append((done, total)))
        assert calls[0][0] == 0 and calls[-1][0] == calls[-1][1] > 0
        assert all(d <= t for d, t in calls)
        reference = ctx.framebuffer()

        with pytest.raises(smash.CancelledError, match="cancelled by the progress callback"):
            draw(ctx, progress=lambda done, total: False)

        class Stop(Exception):
            pass

        def fail(done, total):
            raise Stop("from the callback")

        with pytest.raises(Stop):
            draw(ctx, progress=fail)
        # The per-draw callback is gone again; the context draws the same image.
        ctx.clear((0.1, 0.1, 0.15, 1.0))
        render_phong.setup(ctx, 64)
        draw(ctx)
        np.testing.assert_array_equal(ctx.framebuffer(), reference)

        ctx.set_progress(lambda done, total: False)  # for every draw, until removed
        with pytest.raises(smash.CancelledError):
            draw(ctx)
        ctx.set_progress(None)
        draw(ctx)
