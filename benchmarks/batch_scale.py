"""`quasigrasp batch` at dataset scale: wall time, records per second and peak memory.

Writes a synthetic dataset of N grasps (planar and spatial, 3 to 18 contacts, some with a moving
hand, some under gravity with inertia) into a temporary folder as JSON lines and as Parquet, then
runs the command line on each as a subprocess and reports, per run, the wall time, the records
per second (the run's own time, without process start-up, from its summary line) and the peak
resident memory of the run (its processes' ``ru_maxrss``: for --workers the largest process).

    python benchmarks/batch_scale.py                 # N = 100,000
    python benchmarks/batch_scale.py --n 1000000     # and the 1,000,000-grasp run
    python benchmarks/batch_scale.py --n 100000 --n 1000000 --workers 2 --json out.json
    python benchmarks/batch_scale.py --n 1000000 --keep /tmp/bs --baseline ../old/src   # side by side

On the 2-core machine, "one core" runs pin the process to one CPU (taskset) and one numba thread.
With ``--baseline SRC`` (the ``src`` folder of another checkout, say the last release's, its
compiled core cached once by a first run) every one-core run is made twice, once with that
source and once with this one, one after the other, and the ratio of their records per second
is printed: a comparison measured side by side, on the same machine and files. With ``--keep``
the datasets are kept in that folder, and a later run with the same folder reads them again
instead of writing them.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def synthetic_records(n: int, seed: int = 0, bad_every: int = 0):
    """``n`` grasp dictionaries (yielded one at a time): planar and spatial, n_c 3-18."""
    rng = np.random.default_rng(seed)
    block = 4096
    made = 0
    while made < n:
        b = min(block, n - made)
        dims = rng.choice([2, 3], size=b)
        ncs = rng.integers(3, 19, size=b)
        for k in range(b):
            d, nc = int(dims[k]), int(ncs[k])
            p = rng.normal(size=(nc, d))
            p /= np.linalg.norm(p, axis=1, keepdims=True)
            nrm = -p + 0.35 * rng.normal(size=(nc, d))
            rec: dict = {"dimension": d, "contacts": []}
            moving = rng.random() < 0.3
            hv = 0.1 * rng.normal(size=(nc, d)) if moving else None
            for i in range(nc):
                c = {"point": p[i].tolist(), "normal": nrm[i].tolist()}
                if hv is not None:
                    c["hand_velocity"] = hv[i].tolist()
                rec["contacts"].append(c)
            if rng.random() < 0.5:
                rec["external_wrench"] = rng.normal(size=3 if d == 2 else 6).tolist()
            else:
                g: dict = {"mass": float(rng.uniform(0.5, 2.0)), "center_of_mass": (0.1 * rng.normal(size=d)).tolist(),
                           "acceleration": [0.0, -9.81] if d == 2 else [0.0, 0.0, -9.81]}
                if rng.random() < 0.5:
                    g["inertia"] = 0.1 if d == 2 else [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]
                rec["gravity"] = g
            if bad_every and (made + k) % bad_every == bad_every - 1:
                rec["contacts"][0]["normal"] = [0.0] * d  # a bad record: a zero normal
            yield rec
        made += b


def write_dataset(folder: Path, n: int, reuse: bool = False) -> tuple[Path, Path]:
    import orjson

    from quasigrasp.files.parquet import write_parquet

    jsonl = folder / f"grasps_{n}.jsonl"
    parquet = folder / f"grasps_{n}.parquet"
    if reuse and jsonl.is_file() and parquet.is_file():
        return jsonl, parquet
    with open(jsonl, "wb") as f:
        buf = []
        for rec in synthetic_records(n):
            buf.append(orjson.dumps(rec))
            if len(buf) >= 10000:
                f.write(b"\n".join(buf) + b"\n")
                buf = []
        if buf:
            f.write(b"\n".join(buf) + b"\n")
    write_parquet(parquet, synthetic_records(n), row_group_size=10000, force=True)
    return jsonl, parquet


def run_cli(args: list[str], one_core: bool, source: str | None = None) -> dict:
    """One run of the command line (``source``: another checkout's ``src`` to run instead of this one)."""
    env = dict(os.environ)
    if source:
        env["PYTHONPATH"] = os.pathsep.join([source, env.get("PYTHONPATH", "")]).rstrip(os.pathsep)
    cmd = [sys.executable, "-m", "quasigrasp", "batch", *args, "--quiet"]
    if one_core:
        env["NUMBA_NUM_THREADS"] = "1"
        if shutil.which("taskset"):
            cmd = ["taskset", "-c", "0", *cmd]
    # a wrapper process per run: its children's ru_maxrss is this run's largest process
    wrapper = ("import resource, subprocess, sys; rc = subprocess.run(sys.argv[1:]).returncode; "
               "print('maxrss', resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss, file=sys.stderr); "
               "sys.exit(rc)")
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-c", wrapper, *cmd], capture_output=True, text=True, env=env,
                          check=False)
    wall = time.perf_counter() - t0
    lines = proc.stderr.strip().splitlines()
    peak = int(lines.pop().split()[1]) if lines and lines[-1].startswith("maxrss") else 0
    summary = lines[-1] if lines else ""
    m = re.search(r"in ([\d.]+) s \(([\d,]+) records/s\)", summary)
    out = {"args": args, "one_core": one_core, "returncode": proc.returncode, "wall_s": round(wall, 2),
           "run_s": float(m.group(1)) if m else None, "records_per_s": int(m.group(2).replace(",", "")) if m else None,
           "peak_rss_mib": round(peak / 1024, 1), "summary": summary}
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--n", type=int, action="append", help="dataset sizes (default 100000)")
    ap.add_argument("--workers", type=int, default=2, help="also run --workers N (0: skip)")
    ap.add_argument("--keep", type=Path, default=None, help="write the datasets here and keep them")
    ap.add_argument("--json", type=Path, default=None, help="write the measurements here")
    ap.add_argument("--baseline", default=None, help="another checkout's src folder: each one-core run side by side")
    args = ap.parse_args()
    sizes = args.n or [100_000]
    folder = args.keep or Path(tempfile.mkdtemp(prefix="qg_batch_"))
    folder.mkdir(parents=True, exist_ok=True)
    results = []
    try:
        for n in sizes:
            t0 = time.perf_counter()
            jsonl, parquet = write_dataset(folder, n, reuse=args.keep is not None)
            mib = jsonl.stat().st_size / 2**20, parquet.stat().st_size / 2**20
            print(f"N={n:,}: dataset written in {time.perf_counter() - t0:.0f} s "
                  f"(JSON lines {mib[0]:.0f} MiB, Parquet {mib[1]:.0f} MiB)", flush=True)
            j, pq_ = str(jsonl), str(parquet)

            def o(name: str) -> list[str]:
                return ["-o", str(folder / name), "--force"]

            runs = [([j, "--fast", *o("r1.jsonl")], True),
                    ([pq_, "--fast", *o("r2.parquet")], True),
                    ([pq_, "--fast", *o("r3.jsonl")], True),
                    # the pipeline alone (reading, checking, writing; no kernel runs for this section)
                    ([j, "--fast", "--only", "forces", *o("r4.jsonl")], True),
                    ([pq_, "--fast", "--only", "forces", *o("r5.parquet")], True)]
            if args.workers:
                runs += [([pq_, "--fast", *o("r6.parquet")], False),
                         ([pq_, "--fast", *o("r7.parquet"), "--workers", str(args.workers)], False),
                         ([j, "--fast", *o("r8.jsonl"), "--workers", str(args.workers)], False)]
            for cli_args, one_core in runs:
                shown = " ".join(a if not a.startswith(str(folder)) else Path(a).name for a in cli_args)
                base = run_cli(cli_args, one_core, args.baseline) if args.baseline and one_core else None
                r = run_cli(cli_args, one_core)
                r["n"] = n
                if base is not None:
                    r["baseline"] = base
                results.append(r)
                print(f"  {shown:60s} {'1 core ' if one_core else '2 cores'} wall {r['wall_s']:7.1f} s  "
                      f"run {r['run_s']} s  {r['records_per_s']} rec/s  peak {r['peak_rss_mib']} MiB  "
                      f"(exit {r['returncode']})", flush=True)
                if base is not None:
                    ratio = (r["records_per_s"] or 0) / (base["records_per_s"] or 1)
                    print(f"  {'':60s} baseline {base['records_per_s']} rec/s, peak {base['peak_rss_mib']} MiB "
                          f"(exit {base['returncode']}): this code {ratio:.3f}x", flush=True)
            for f in folder.glob("r*.*"):
                f.unlink() if f.is_file() else shutil.rmtree(f)
            if not args.keep:
                jsonl.unlink()
                parquet.unlink()
    finally:
        if not args.keep:
            shutil.rmtree(folder, ignore_errors=True)
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")


if __name__ == "__main__":
    main()
