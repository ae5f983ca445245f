#!/usr/bin/env python3
"""The shading functions of sh/shading.h against numpy.

Runs shading_eval (the functions compiled by libsh, run on the SMASH
simulator in reference and accurate precision, on the inputs it prints) and
computes each function with numpy in float64 from the same float32 inputs,
with GLSL's definitions (lerp: HLSL's a + t (b - a)).

Bound: |machine - numpy| <= 4e-6 |numpy| + 2e-6 in reference precision
(every operation in fp64, each result rounded to float: a few float ulps of
the fp64 formula), and 2e-5 |numpy| + 1e-5 in accurate precision (its
reciprocal and square root are within documented bounds of the exact ones,
and smoothstep divides by edge widths down to 0.1). Lanes within 1e-4 of a
discontinuity (refract's k = 0, faceforward's dot = 0) are left out: there
float rounding may pick either side, in numpy as in the machine.

usage: shading_numpy_test.py SHADING_EVAL
"""
import json
import subprocess
import sys

import numpy as np


def clamp(x, lo, hi):
    return np.minimum(np.maximum(x, lo), hi)


def smoothstep(e0, e1, x):
    t = clamp((x - e0) / (e1 - e0), 0.0, 1.0)
    return t * t * (3.0 - 2.0 * t)


def dot3(a, b):
    return np.sum(a[:, :3] * b[:, :3], axis=1, keepdims=True)


def wide(v3):
    return np.concatenate([v3, np.zeros((v3.shape[0], 1))], axis=1)


def reflect(i, n):
    return wide(i[:, :3] - 2.0 * dot3(n, i) * n[:, :3])


def refract_k(i, n, eta):
    d = dot3(n, i)
    return 1.0 - eta * eta * (1.0 - d * d)


def refract(i, n, eta):
    d = dot3(n, i)
    k = refract_k(i, n, eta)
    r = eta * i[:, :3] - (eta * d + np.sqrt(np.maximum(k, 0.0))) * n[:, :3]
    return wide(np.where(k < 0.0, 0.0, r))


def faceforward(n, i, nref):
    return wide(np.where(dot3(nref, i) < 0.0, n[:, :3], -n[:, :3]))


# name -> (expected(a, b, t), lanes near a discontinuity or None)
EXPECTED = {
    "sign": (lambda a, b, t: np.sign(a), None),
    "step": (lambda a, b, t: np.where(b < a, 0.0, 1.0), None),
    "step_scalar_edge": (lambda a, b, t: np.where(b < a[:, :1], 0.0, 1.0), None),
    "step_number_edge": (lambda a, b, t: np.where(b < np.float32(0.25), 0.0, 1.0), None),
    "smoothstep": (lambda a, b, t: smoothstep(a, b, t), None),
    "smoothstep_number_edges": (lambda a, b, t: smoothstep(-0.5, 1.25, t), None),
    "reflect": (lambda a, b, t: reflect(a, b), None),
    "refract": (lambda a, b, t: refract(a, b, t[:, :1]),
                lambda a, b, t: np.abs(refract_k(a, b, t[:, :1]))[:, 0] < 1e-4),
    "refract_number_eta": (lambda a, b, t: refract(a, b, 1.5),
                           lambda a, b, t: np.abs(refract_k(a, b, 1.5))[:, 0] < 1e-4),
    "faceforward": (lambda a, b, t: faceforward(a, b, t), lambda a, b, t: np.abs(dot3(t, b))[:, 0] < 1e-4),
    "lerp": (lambda a, b, t: a + t * (b - a), None),
    "lerp_scalar_t": (lambda a, b, t: a + t[:, :1] * (b - a), None),
    "lerp_number_t": (lambda a, b, t: a + np.float32(0.3) * (b - a), None),
    "mix": (lambda a, b, t: a * (1.0 - t) + b * t, None),
}
BOUNDS = {"reference": (4e-6, 2e-6), "accurate": (2e-5, 1e-5)}


def main() -> int:
    out = subprocess.run([sys.argv[1]], check=True, capture_output=True, text=True).stdout
    data = json.loads(out)
    failures, checked = [], 0
    seen = set()
    for case in data["cases"]:
        name = case["name"]
        seen.add(name)
        if name not in EXPECTED:
            failures.append(f"{name}: no numpy definition in this test")
            continue
        inputs = np.array(case["inputs"], dtype=np.float32).astype(np.float64)  # lanes x 3 x 4
        a, b, t = inputs[:, 0], inputs[:, 1], inputs[:, 2]
        expect_fn, near_fn = EXPECTED[name]
        want = expect_fn(a, b, t)
        keep = np.ones(len(a), dtype=bool) if near_fn is None else ~near_fn(a, b, t)
        for mode, (rel, absolute) in BOUNDS.items():
            got = np.array(case["outputs"][mode], dtype=np.float64)
            err = np.abs(got - want)
            bad = (err > rel * np.abs(want) + absolute) & keep[:, None]
            checked += int(keep.sum()) * 4
            for lane, comp in zip(*np.nonzero(bad)):
                failures.append(f"{name} [{mode}] lane {lane} component {comp}: machine {got[lane, comp]!r}, "
                                f"numpy {want[lane, comp]!r}, inputs {inputs[lane].tolist()}")
    for name in EXPECTED:
        if name not in seen:
            failures.append(f"{name}: shading_eval printed no such case")
    for f in failures[:40]:
        print("FAIL", f)
    print(f"{checked} components checked, {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
