"""Helpers of the batch tests (tests/batch/conftest.py puts this folder on sys.path): small synthetic
datasets (planar and spatial, 3-18 contacts, some with a moving hand, some under gravity with inertia),
and the command line as a subprocess."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def synthetic(n: int, seed: int = 0) -> list[dict]:
    """``n`` grasp dictionaries of every kind the fast path reads."""
    rng = np.random.default_rng(seed)
    out = []
    for k in range(n):
        d = int(rng.choice([2, 3]))
        nc = int(rng.integers(3, 19)) if k % 7 else int(rng.integers(1, 4))
        p = rng.normal(size=(nc, d))
        p /= np.linalg.norm(p, axis=1, keepdims=True)
        nrm = -p + 0.35 * rng.normal(size=(nc, d))
        rec: dict = {"dimension": d, "contacts": []}
        hv = 0.1 * rng.normal(size=(nc, d)) if k % 3 == 0 else None
        for i in range(nc):
            c = {"point": p[i].tolist(), "normal": nrm[i].tolist()}
            if hv is not None:
                c["hand_velocity"] = hv[i].tolist()
            rec["contacts"].append(c)
        if k % 2:
            rec["external_wrench"] = rng.normal(size=3 if d == 2 else 6).tolist()
        else:
            g: dict = {"mass": float(rng.uniform(0.5, 2.0)), "center_of_mass": (0.1 * rng.normal(size=d)).tolist(),
                       "acceleration": [0.0, -9.81] if d == 2 else [0.0, 0.0, -9.81]}
            if k % 4 == 0:
                g["inertia"] = 0.1 if d == 2 else [[0.1, 0, 0], [0, 0.1, 0], [0, 0, 0.1]]
            rec["gravity"] = g
        if k % 5 == 0:
            rec["name"] = f"grasp {k}"
        out.append(rec)
    # a few the compiled kernels find indeterminate or in closure: a box on a floor, a V-groove
    out[1] = {"dimension": 2, "contacts": [{"point": [-1, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]}],
              "gravity": {"mass": 1.0, "center_of_mass": [0, 1], "acceleration": [0, -9.81], "inertia": 0.5}}
    out[2] = {"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}, {"point": [1, 0], "normal": [0, 1]},
                                           {"point": [0, 0.5], "normal": [1, 0]}],
              "external_wrench": [-0.5, -1, -0.5]}
    return out


#: bad records and the errors the grasp-file parser gives them
BAD = [
    ({"dimension": 2, "contacts": []}, "contacts: at least one contact is required"),
    ({"dimension": 5, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "external_wrench": [0, 0, 0]},
     "dimension: expected 2 (planar) or 3 (spatial), got 5"),
    ({"dimension": 2, "contacts": [{"point": [0, 0, 1], "normal": [0, 1]}], "external_wrench": [0, 0, 0]},
     "contacts[0].point: expected 2 numbers, got 3"),
    ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 0]}], "external_wrench": [0, 0, 0]},
     "contacts[0].normal: is zero"),
    ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "gravity": {"mass": -1,
      "center_of_mass": [0, 0], "acceleration": [0, -1]}}, "gravity.mass: must be positive, got -1"),
    ({"dimension": 2, "contacts": [{"point": [0, 0], "normal": [0, 1]}], "external_wrench": [0, 0]},
     "external_wrench: expected 3 numbers, got 2"),
]


def write_jsonl(path: Path, records: list, extra_lines: dict[int, str] | None = None) -> Path:
    lines = [json.dumps(r) for r in records]
    for at, text in sorted((extra_lines or {}).items()):
        lines.insert(at, text)
    path.write_text("\n".join(lines) + "\n")
    return path


def read_jsonl(path: Path | str) -> list[dict]:
    return [json.loads(x) for x in Path(path).read_text().splitlines()]


def subprocess_env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = str(ROOT / "src") + os.pathsep + env.get("PYTHONPATH", "")
    env["NUMBA_NUM_THREADS"] = "1"
    return env


def cli(args: list[str], **kw) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "quasigrasp", "batch", *args], capture_output=True, text=True,
                          env=subprocess_env(), timeout=kw.pop("timeout", 300), check=False, **kw)
