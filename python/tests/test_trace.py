"""Shader traces through the Python package (Context.trace_pixel / trace_result, docs/debugging.md)."""

import numpy as np

import render_phong
import smash


def test_trace_pixel_changes_no_pixel_and_reports_the_written_colour(artifacts):
    size = 32
    with smash.Context() as plain:
        plain.load(artifacts / "phong.smb")
        render_phong.render(plain, size)
        untraced = plain.framebuffer_float()
    with smash.Context() as ctx:
        ctx.load(artifacts / "phong.smb")
        ctx.trace_pixel(16, 16)
        render_phong.render(ctx, size)
        pixels = ctx.framebuffer_float()
        trace = ctx.trace_result()
    np.testing.assert_array_equal(pixels, untraced)
    [fragment] = trace["fragments"]
    assert fragment["fate"] == "written" and fragment["outputs_match"]
    assert fragment["color"] == pixels[16, 16].tolist()
    # The last output is the pixel position the fragment stage gave it.
    assert fragment["program"]["outputs"][-1]["value"] == [16, 16]
