"""`qg.analyze` on big grasps (issue 13): wall time and peak memory against the number of contacts.

Two random grasps per size, planar and spatial:

* ``ring``: contacts on a circle (sphere) with inward normals tilted at random, under gravity,
  which has form closure;
* ``floor``: contacts on a floor with upward normals under gravity (no form closure, a first-order
  stable motion with statically indeterminate intensities: the force ranges' case).

Each size runs in a subprocess of its own (peak RSS is the child's ``ru_maxrss``), and reports the
time of each piece (form closure, strong force closure, motion, forces, sensitivity) and of the
whole ``analyze``.

    python benchmarks/big_grasps.py                              # n_c = 100, 1000, 10000, 100000
    python benchmarks/big_grasps.py --n 1000 --engine fast --kind floor --json out.json
"""

from __future__ import annotations

import argparse
import json
import resource
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def make_grasp(kind: str, dim: int, n_c: int, seed: int = 0):
    import numpy as np

    import quasigrasp as qg

    rng = np.random.default_rng(seed + n_c + 7 * dim)
    if kind == "ring":
        d = rng.normal(size=(n_c, dim))
        d /= np.linalg.norm(d, axis=1, keepdims=True)
        pts = d
        nrm = -d + 0.3 * rng.normal(size=(n_c, dim))
    else:
        pts = rng.uniform(-1.0, 1.0, size=(n_c, dim))
        pts[:, -1] = 0.0
        nrm = np.zeros((n_c, dim))
        nrm[:, -1] = 1.0
    nrm /= np.linalg.norm(nrm, axis=1, keepdims=True)
    down = np.zeros(dim)
    down[-1] = -9.81
    com = np.zeros(dim)
    com[-1] = 0.5 if kind == "floor" else 0.0
    gravity = qg.Gravity(1.0, com, down)
    return (qg.Grasp.planar if dim == 2 else qg.Grasp.spatial)(pts, nrm, gravity=gravity)


def run_one(kind: str, dim: int, n_c: int, engine: str) -> dict:
    """In this process: time each piece of ``analyze`` and the whole (after a warm-up)."""
    import quasigrasp as qg
    from quasigrasp.closure.size import engine_for
    from quasigrasp.motion.forces import force_indeterminacy
    from quasigrasp.motion.sensitivity import motion_sensitivity

    qg.analyze(make_grasp(kind, dim, 8), engine=engine)  # compile / load the core, import everything
    g = make_grasp(kind, dim, n_c)
    out: dict = {"kind": kind, "space": "planar" if dim == 2 else "spatial", "n_c": n_c, "engine": engine}
    done: dict = {}

    def timed(name: str, fn) -> None:
        t0 = time.perf_counter()
        try:
            done[name] = fn()
            out[name] = time.perf_counter() - t0
        except Exception as exc:  # MemoryError too: the table says what failed
            out[name] = None
            out.setdefault("errors", {})[name] = f"{type(exc).__name__}: {str(exc)[:80]}"

    eng = engine_for(engine, n_c)
    timed("form", lambda: qg.form_closure(g, engine=eng))
    timed("strong", lambda: qg.strong_force_closure(g, engine=eng, form=done.get("form")))
    timed("motion", lambda: qg.predict_motion(g, eng))
    if "motion" in done:
        timed("forces", lambda: force_indeterminacy(g, done["motion"], eng))
        timed("sensitivity", lambda: motion_sensitivity(g, done["motion"]))
    timed("analyze", lambda: qg.analyze(g, engine=engine))
    a = done.get("analyze")
    if a is not None:
        out.update(closure=a.closure, status=a.motion.status.value, force=a.forces.status.value)
    out["rss_mb"] = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, action="append", help="numbers of contacts (repeatable)")
    ap.add_argument("--kind", action="append", choices=["ring", "floor"])
    ap.add_argument("--space", action="append", choices=["planar", "spatial"])
    ap.add_argument("--engine", default="auto")
    ap.add_argument("--timeout", type=float, default=900.0)
    ap.add_argument("--json", type=Path)
    ap.add_argument("--child", nargs=3, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        kind, dim, n_c = args.child[0], int(args.child[1]), int(args.child[2])
        print(json.dumps(run_one(kind, dim, n_c, args.engine)))
        return
    rows = []
    print(f"{'space':8} {'kind':6} {'n_c':>7} {'form':>7} {'strong':>7} {'motion':>7} {'forces':>7} {'sens':>6} "
          f"{'analyze':>8} {'RSS MB':>7}  answer", flush=True)
    for space in args.space or ["planar", "spatial"]:
        for kind in args.kind or ["ring", "floor"]:
            for n_c in args.n or [100, 1000, 10000, 100000]:
                cmd = [sys.executable, __file__, "--engine", args.engine, "--child", kind,
                       "2" if space == "planar" else "3", str(n_c)]
                try:
                    p = subprocess.run(cmd, capture_output=True, text=True, timeout=args.timeout, cwd=ROOT)
                except subprocess.TimeoutExpired:
                    print(f"{space:8} {kind:6} {n_c:>7}  timed out after {args.timeout:.0f} s", flush=True)
                    continue
                if p.returncode != 0:
                    print(f"{space:8} {kind:6} {n_c:>7}  failed: {p.stderr.strip().splitlines()[-1:]}", flush=True)
                    continue
                r = json.loads(p.stdout.strip().splitlines()[-1])
                rows.append(r)

                def f(key: str, width: int, r: dict = r) -> str:
                    v = r.get(key)
                    return f"{'-':>{width}}" if v is None else f"{v:{width}.2f}"

                answer = f"{r.get('closure')}/{r.get('status')}/{r.get('force')}" if "closure" in r else ""
                errors = "; ".join(f"{k}: {v}" for k, v in r.get("errors", {}).items())
                print(f"{space:8} {kind:6} {n_c:>7} {f('form', 7)} {f('strong', 7)} {f('motion', 7)} "
                      f"{f('forces', 7)} {f('sensitivity', 6)} {f('analyze', 8)} {r['rss_mb']:7.0f}  "
                      f"{answer}{errors}", flush=True)
    if args.json:
        args.json.write_text(json.dumps(rows, indent=1) + "\n")


if __name__ == "__main__":
    main()
