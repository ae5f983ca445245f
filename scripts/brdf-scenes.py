#!/usr/bin/env python3
"""Writes the scenes of the material-mapped satin BRDF (section 5.2) for
factors made by examples/tools/factor_brdf:

  brdf-scenes.py FACTORS0 FACTORS1 OUTDIR

FACTORS0 (parabolic maps) is material 0, FACTORS1 (cube maps) material 1;
each directory holds factorization.json and the maps it names. The scale
factors alpha_m come from factorization.json, so they are written here
rather than kept in a static scene. Writes OUTDIR/brdf_unrolled.json
(5.2.2) and OUTDIR/brdf_conditional.json (5.2.3); the second renders the
Figure 1 panel out/figure1/brdf.png. OUTDIR/brdf_analytic.json renders the
ground truth out/brdf/analytic.png: the analytic BRDF that was factored
(its parameters from factorization.json) evaluated per fragment by
brdf_analytic (examples/shaders/satin_analytic.h), with the same vertex
shader, light, view and material maps (issue 19).
"""
import json
import os
import sys

# The panel's light (view space) and material pattern (issue 19).
LIGHT_POSITION = [0.8, 1.2, 1.0]
LIGHT_COLOR = [16, 16, 16]
SQUARES = 8


def main():
    if len(sys.argv) != 4:
        sys.exit(__doc__)
    f0, f1, outdir = sys.argv[1:]
    with open(os.path.join(f0, "factorization.json")) as f:
        j0 = json.load(f)
    with open(os.path.join(f1, "factorization.json")) as f:
        j1 = json.load(f)
    m0, m1 = j0["parabolic"], j1["cube"]
    b0, b1 = j0["brdf"], j1["brdf"]
    for b in (b0, b1):
        if b["name"] != "ashikhmin-shirley":
            sys.exit("brdf-scenes.py: the analytic shader evaluates ashikhmin-shirley, not " + b["name"])
    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))

    def rel(path):
        return os.path.relpath(os.path.abspath(path), os.path.abspath(outdir))

    clamp = {"wrap": "clamp"}
    # The panel (issue 19): the light above, to the right and in front, so
    # that the mirror directions of both materials fall on the visible half
    # of the sphere; material squares SQUARES around and SQUARES from pole to
    # pole, so the pattern repeats across the sphere.
    common = {
        "modelview": [{"translate": [0, 0, -3]}, {"rotate": {"axis": [1, 0, 0], "degrees": 25}},
                      {"rotate": {"axis": [0, 1, 0], "degrees": -20}}],
        "perspective": {"perspective": {"fovy": 45, "aspect": "auto", "near": 0.5, "far": 10}},
        "light_position": LIGHT_POSITION,
        "light_color": LIGHT_COLOR,
    }
    mat = {
        "hf_mat0": {"checkerboard": {"size": 256, "squares": SQUARES, "colors": [[1], [0]]}, "sampler": {"filter": "nearest"}},
        "hf_mat1": {"checkerboard": {"size": 256, "squares": SQUARES, "colors": [[0], [1]]}, "sampler": {"filter": "nearest"}},
    }
    factored = {
        "hf_p0": {"file": rel(os.path.join(f0, m0["p"])), "sampler": clamp},
        "hf_q0": {"file": rel(os.path.join(f0, m0["q"])), "sampler": clamp},
        "hf_p1": {"file": rel(os.path.join(f1, m1["p"])), "target": "cube"},
        "hf_q1": {"file": rel(os.path.join(f1, m1["q"])), "target": "cube"},
    }
    analytic = {}
    for m, b in ((0, b0), (1, b1)):
        analytic["as_n%d" % m] = [b["nu"], b["nv"]]
        analytic["as_rs%d" % m] = b["rs"]
        analytic["as_rd%d" % m] = b["rd"]
    variants = (
        ("unrolled", "out/brdf/unrolled.png", "Material-mapped separable BRDFs (section 5.2, the unrolled fragment "
         "shader of 5.2.2)"),
        ("conditional", "out/figure1/brdf.png", "Material-mapped separable BRDFs (section 5.2, the conditional "
         "fragment shader of 5.2.3)"),
        ("analytic", "out/brdf/analytic.png", "The ground truth of the factored satin: the analytic BRDF that "
         "factor_brdf factored, evaluated per fragment (examples/shaders/satin_analytic.h)"),
    )
    # For shc bench (scripts/bench-satin.sh): both materials in parabolic
    # maps, or both in cube maps (examples/shaders/brdf_maps.cpp).
    c0, p1 = j0["cube"], j1["parabolic"]
    maps = {
        "parabolic": ({"hf_p1": {"file": rel(os.path.join(f1, p1["p"])), "sampler": clamp},
                       "hf_q1": {"file": rel(os.path.join(f1, p1["q"])), "sampler": clamp}}, m0["alpha"], p1["alpha"]),
        "cube": ({"hf_p0": {"file": rel(os.path.join(f0, c0["p"])), "target": "cube"},
                  "hf_q0": {"file": rel(os.path.join(f0, c0["q"])), "target": "cube"}}, c0["alpha"], m1["alpha"]),
    }
    variants += (
        ("parabolic", "out/brdf/parabolic.png", "The factored satin with parabolic maps for both materials "
         "(examples/shaders/brdf_maps.cpp, for shc bench)"),
        ("cube", "out/brdf/cube.png", "The factored satin with cube maps for both materials "
         "(examples/shaders/brdf_maps.cpp, for shc bench)"),
    )
    for variant, output, what in variants:
        attributes = dict(common)
        textures = dict(mat)
        if variant == "analytic":
            attributes.update(analytic)
        else:
            attributes["hf_alpha0"] = m0["alpha"]
            attributes["hf_alpha1"] = m1["alpha"]
            textures.update(factored)
        if variant in maps:
            textures.update(maps[variant][0])
            attributes["hf_alpha0"], attributes["hf_alpha1"] = maps[variant][1], maps[variant][2]
        scene = {
            "description": what + ": a satin anisotropic along the tangent (material 0, parabolic maps) and one "
                           "along the bitangent (material 1, cube maps), in alternating squares. Written by "
                           "scripts/brdf-scenes.py.",
            "artifact": rel(os.path.join(root, "out/shaders%s/brdf_%s.smb" % ("-maps" if variant in maps else "", variant))),
            "attributes": attributes,
            "textures": textures,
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
        # One material at a time (the other's map zero): its PSNR alone
        # (scripts/figure1.sh measures these; not part of the figure).
        if variant in ("conditional", "analytic"):
            for m in range(2):
                one = json.loads(json.dumps(scene))
                one["textures"]["hf_mat%d" % (1 - m)] = {"constant": [0], "sampler": {"filter": "nearest"}}
                name = "factored" if variant == "conditional" else "analytic"
                one["output"] = rel(os.path.join(root, "out/brdf/%s_mat%d.png" % (name, m)))
                one["description"] = scene["description"] + " Material %d only." % m
                path = os.path.join(outdir, "brdf_%s_mat%d.json" % (variant, m))
                with open(path + ".tmp", "w") as f:
                    json.dump(one, f, indent=2)
                    f.write("\n")
                os.replace(path + ".tmp", path)

if __name__ == "__main__":
    main()
