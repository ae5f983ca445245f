#!/usr/bin/env python3
"""Writes the scenes of the material-mapped satin BRDF (section 5.2) for
factors made by examples/tools/factor_brdf:

  brdf-scenes.py FACTORS0 FACTORS1 OUTDIR

FACTORS0 (parabolic maps) is material 0, FACTORS1 (cube maps) material 1;
each directory holds factorization.json and the maps it names. The scale
factors alpha_m come from factorization.json, so they are written here
rather than kept in a static scene. Writes OUTDIR/brdf_unrolled.json
(5.2.2) and OUTDIR/brdf_conditional.json (5.2.3); the second renders the
Figure 1 panel out/figure1/brdf.png.
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    f0, f1, outdir = sys.argv[1:]
    with open(os.path.join(f0, "factorization.json")) as f:
        m0 = json.load(f)["parabolic"]
    with open(os.path.join(f1, "factorization.json")) as f:
        m1 = json.load(f)["cube"]
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

    def rel(path):
        return os.path.relpath(os.path.abspath(path), os.path.abspath(outdir))

    clamp = {"wrap": "clamp"}
    for variant, output in (("unrolled", "out/brdf/unrolled.png"), ("conditional", "out/figure1/brdf.png")):
        scene = {
            "description": "Material-mapped separable BRDFs (section 5.2, the %s fragment shader): a satin factored "
                           "along the tangent (parabolic maps) and one along the bitangent (cube maps), in "
                           "alternating squares. Written by scripts/brdf-scenes.py." % variant,
            "artifact": rel(os.path.join(root, "out/shaders/brdf_%s.smb" % variant)),
            "attributes": {
                "modelview": [{"translate": [0, 0, -3]}, {"rotate": {"axis": [1, 0, 0], "degrees": 25}},
                              {"rotate": {"axis": [0, 1, 0], "degrees": -20}}],
                "perspective": {"perspective": {"fovy": 45, "aspect": "auto", "near": 0.5, "far": 10}},
                "light_position": [1, 1.5, 0.5],
                "light_color": [24, 24, 24],
                "hf_alpha0": m0["alpha"],
                "hf_alpha1": m1["alpha"],
            },
            "textures": {
                "hf_mat0": {"checkerboard": {"size": 256, "squares": 4, "colors": [[1], [0]]}, "sampler": {"filter": "nearest"}},
                "hf_mat1": {"checkerboard": {"size": 256, "squares": 4, "colors": [[0], [1]]}, "sampler": {"filter": "nearest"}},
                "hf_p0": {"file": rel(os.path.join(f0, m0["p"])), "sampler": clamp},
                "hf_q0": {"file": rel(os.path.join(f0, m0["q"])), "sampler": clamp},
                "hf_p1": {"file": rel(os.path.join(f1, m1["p"])), "target": "cube"},
                "hf_q1": {"file": rel(os.path.join(f1, m1["q"])), "target": "cube"},
            },
            "geometry": [{"sphere": {"slices": 96, "stacks": 48}}],
            "inputs": ["uv", "tangent", "bitangent", "position"],
            "resolution": [512, 512],
            "clear": [0.08, 0.08, 0.1, 1],
            "cull": "back",
            "output": rel(os.path.join(root, output)),
        }
        os.makedirs(outdir, exist_ok=True)
        path = os.path.join(outdir, "brdf_%s.json" % variant)
        tmp = path + ".tmp"
        with open(tmp, "w") as f:
            json.dump(scene, f, indent=2)
            f.write("\n")
        os.replace(tmp, path)


if __name__ == "__main__":
    main()
