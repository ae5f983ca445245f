"""pick_check.py BENCH_JSON SCENE_JSON: checks the pick of `shc bench --pick
--json BENCH_JSON` against the table it came with, independently of shc:
the picked variant meets every bound of the scene's "tolerance" and no
variant that meets them all is faster."""
import json
import math
import sys

bench = json.load(open(sys.argv[1]))
tol = json.load(open(sys.argv[2]))["tolerance"]
rows = {r["variant"]: r for r in bench["variants"]}


def meets(r):
    psnr = math.inf if r["psnr_db"] is None else r["psnr_db"]
    return (r["max_abs"] <= tol.get("max_abs", math.inf) and r["rmse"] <= tol.get("max_rms", math.inf)
            and psnr >= tol.get("psnr", -math.inf))


pick = bench["pick"]
chosen = rows[pick["variant"]]
assert meets(chosen), (pick, chosen, tol)
faster = [v for v, r in rows.items() if meets(r) and r["median_ms"] < chosen["median_ms"]]
assert not faster, ("faster variants meet the tolerance", faster, pick)
assert pick["precision"] in ("reference", "accurate", "fast", "half"), pick
print("pick", pick["variant"], "meets", tol, "and is the fastest that does")
