"""Random grasps and independent oracles shared by the motion tests.

Nothing here uses quasigrasp's LP, normalisation or wrench-matrix code: W_n is built with
numpy from points and normals, and the oracles solve the velocity formulation (13), (3')
with ``scipy.optimize.linprog``.

Import from a test file as ``import _gen as gen`` (tests/conftest.py puts this folder on
``sys.path``; the test folders are not packages).

Draw kinds (``Draw.kind``), each with random points in [-1, 1]^dim and random normals:

* ``"stable"``: g_ext = -W_S c0_S with |S| = n_q contacts, c0_S in [0.2, 1], and
  b = W^T q0 - s with s_S = 0 and s_i in [0.1, 1] off S (or q0 = 0, b = 0): q0 is the unique
  optimum (Theorem 2) and c0 the intensities, by construction (strict complementarity).
* ``"indeterminate"``: the same with |S| < n_q (b = 0 variant: only the contacts of S).
* ``"unstable"``: fewer than n_q contacts (or gravity with a random direction) and a random
  external wrench: generically no equilibrium.
* ``"infeasible"``: two contacts at one point with opposite normals and b_i + b_j > 0.
* ``"random"``: everything random (gravity or a random wrench; b = 0 in 40 % of draws).
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import linprog

import quasigrasp as qg

KINDS = ("stable", "indeterminate", "unstable", "infeasible", "random")


def unit_rows(a: np.ndarray) -> np.ndarray:
    return a / np.linalg.norm(a, axis=1, keepdims=True)


def wrench_matrix(points: np.ndarray, normals: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """Independent W_n: column i is (n_i, (p_i - r) x n_i) with unit n_i."""
    n = unit_rows(np.asarray(normals, float))
    p = np.asarray(points, float)
    if reference is not None:
        p = p - reference
    if p.shape[1] == 2:
        m = (p[:, 0] * n[:, 1] - p[:, 1] * n[:, 0])[None, :]
    else:
        m = np.cross(p, n).T
    return np.vstack([n.T, m])


def twist_rotation(rot: np.ndarray) -> np.ndarray:
    """How a wrench/twist transforms when the whole grasp is rotated by ``rot``."""
    if rot.shape[0] == 2:
        out = np.eye(3)
        out[:2, :2] = rot
        return out
    out = np.zeros((6, 6))
    out[:3, :3] = rot
    out[3:, 3:] = rot
    return out


def random_rotation(rng: np.random.Generator, dim: int) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(dim, dim)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def tangent_noise(rng: np.random.Generator, normals: np.ndarray) -> np.ndarray:
    v = rng.normal(size=normals.shape)
    return v - np.sum(v * normals, axis=1, keepdims=True) * normals


@dataclass
class Draw:
    dim: int
    points: np.ndarray
    normals: np.ndarray  # unit
    hand_velocity: np.ndarray  # full vectors; b_i = n_i . v_i
    kind: str
    wrench: np.ndarray | None = None
    gravity: tuple[float, np.ndarray, np.ndarray] | None = None  # mass, com, acceleration
    expected: str | None = None
    q0: np.ndarray | None = None
    c0: np.ndarray | None = None
    extra: dict = field(default_factory=dict)

    @property
    def n_q(self) -> int:
        return 3 if self.dim == 2 else 6

    @property
    def n_c(self) -> int:
        return self.points.shape[0]

    @property
    def w(self) -> np.ndarray:
        return wrench_matrix(self.points, self.normals)

    @property
    def b(self) -> np.ndarray:
        return np.sum(self.normals * self.hand_velocity, axis=1)

    @property
    def g(self) -> np.ndarray:
        if self.wrench is not None:
            return self.wrench
        m, com, acc = self.gravity
        f = m * acc
        if self.dim == 2:
            return np.array([f[0], f[1], com[0] * f[1] - com[1] * f[0]])
        return np.concatenate([f, np.cross(com, f)])

    def grasp(self, order=None) -> qg.Grasp:
        kw = {"hand_velocity": self.hand_velocity}
        if self.wrench is not None:
            kw["external_wrench"] = self.wrench
        else:
            m, com, acc = self.gravity
            kw["gravity"] = qg.Gravity(m, com, acc)
        build = qg.Grasp.planar if self.dim == 2 else qg.Grasp.spatial
        g = build(self.points, self.normals, **kw)
        return g if order is None else g.permuted(order)

    def moved(self, rot: np.ndarray, shift: np.ndarray) -> qg.Grasp:
        """The same grasp after the rigid motion p -> rot p + shift (reference point moved along)."""
        kw = {"hand_velocity": self.hand_velocity @ rot.T, "reference_point": shift}
        if self.wrench is not None:
            kw["external_wrench"] = twist_rotation(rot) @ self.wrench
        else:
            m, com, acc = self.gravity
            kw["gravity"] = qg.Gravity(m, rot @ com + shift, rot @ acc)
        build = qg.Grasp.planar if self.dim == 2 else qg.Grasp.spatial
        return build(self.points @ rot.T + shift, self.normals @ rot.T, **kw)

    def with_b(self, b: np.ndarray) -> Draw:
        """The same draw with hand normal velocities ``b`` (tangential parts kept)."""
        hv = self.hand_velocity + (b - self.b)[:, None] * self.normals
        return replace(self, hand_velocity=hv)


def _contacts(rng: np.random.Generator, n_c: int, dim: int) -> tuple[np.ndarray, np.ndarray]:
    return rng.uniform(-1, 1, size=(n_c, dim)), unit_rows(rng.normal(size=(n_c, dim)))


def _hand(rng: np.random.Generator, normals: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hand velocities with normal parts b; exactly zero when b = 0 (a tangential part would
    leave b at rounding-noise size, which the library scales up: see test_situations)."""
    if not np.any(b):
        return np.zeros_like(normals)
    return b[:, None] * normals + tangent_noise(rng, normals)


def _random_gravity(rng: np.random.Generator, dim: int) -> tuple[float, np.ndarray, np.ndarray]:
    """Mass, centre of mass and a gravity acceleration of 9.81 in a random direction."""
    return float(rng.uniform(0.5, 3)), rng.uniform(-1, 1, size=dim), 9.81 * unit_rows(rng.normal(size=(1, dim)))[0]


def random_draw(rng: np.random.Generator, kind: str, dim: int | None = None, n_c: int | None = None,
                zero_b: bool | None = None, k: int | None = None) -> Draw:
    dim = int(rng.choice([2, 3])) if dim is None else dim
    n_q = 3 if dim == 2 else 6
    if kind in ("stable", "indeterminate"):
        want, k_want = n_c, k
        zero_b = bool(rng.random() < 0.35) if zero_b is None else zero_b
        if kind == "stable":
            k = n_q
            n_c = int(rng.integers(n_q, 11))
        else:
            k = int(rng.integers(1, n_q))
            n_c = k if zero_b else int(rng.integers(k, 11))
        if k_want is not None:
            k = k_want
            n_c = max(n_c, k)
        if want is not None:
            n_c = want
            k = min(k, n_c)
        while True:
            p, n = _contacts(rng, n_c, dim)
            w = wrench_matrix(p, n)
            s_idx = rng.choice(n_c, size=k, replace=False)
            sv = np.linalg.svd(w[:, s_idx], compute_uv=False)
            if sv[-1] > 0.05 * sv[0]:
                break
        c0 = np.zeros(n_c)
        c0[s_idx] = rng.uniform(0.2, 1.0, size=k)
        g = -w @ c0
        if zero_b:
            q0 = np.zeros(n_q)
            b = np.zeros(n_c)
        else:
            q0 = rng.normal(size=n_q)
            slack = rng.uniform(0.1, 1.0, size=n_c)
            slack[s_idx] = 0.0
            b = w.T @ q0 - slack
        expected = "first_order_stable" if kind == "stable" else kind
        return Draw(dim, p, n, _hand(rng, n, b), kind, wrench=g, expected=expected, q0=q0, c0=c0,
                    extra={"support": np.sort(s_idx), "zero_b": zero_b})
    if kind == "unstable":
        if rng.random() < 0.5:
            n_c = int(rng.integers(1, n_q))
            p, n = _contacts(rng, n_c, dim)
            b = np.zeros(n_c) if rng.random() < 0.4 else rng.normal(size=n_c)
            return Draw(dim, p, n, _hand(rng, n, b), kind, wrench=rng.normal(size=n_q), expected="unstable")
        n_c = int(rng.integers(1, 11))
        p, n = _contacts(rng, n_c, dim)
        b = np.zeros(n_c) if rng.random() < 0.4 else rng.normal(size=n_c)
        grav = _random_gravity(rng, dim)
        return Draw(dim, p, n, _hand(rng, n, b), kind, gravity=grav, expected=None)
    if kind == "infeasible":
        n_c = int(rng.integers(2, 11))
        p, n = _contacts(rng, n_c, dim)
        i, j = rng.choice(n_c, size=2, replace=False)
        p[j] = p[i]
        n[j] = -n[i]
        b = rng.normal(size=n_c)
        b[j] = -b[i] + rng.uniform(0.1, 1.0)
        return Draw(dim, p, n, _hand(rng, n, b), kind, wrench=rng.normal(size=n_q), expected="infeasible",
                    extra={"pair": (int(i), int(j))})
    # fully random
    n_c = int(rng.integers(1, 11))
    p, n = _contacts(rng, n_c, dim)
    b = np.zeros(n_c) if rng.random() < 0.4 else rng.normal(size=n_c)
    if rng.random() < 0.5:
        grav = _random_gravity(rng, dim)
        return Draw(dim, p, n, _hand(rng, n, b), kind, gravity=grav)
    return Draw(dim, p, n, _hand(rng, n, b), kind, wrench=rng.normal(size=n_q))


def mixture(seed: int, count: int) -> list[Draw]:
    rng = np.random.default_rng(seed)
    kinds = rng.choice(KINDS, size=count, p=[0.22, 0.22, 0.18, 0.18, 0.20])
    return [random_draw(rng, str(k)) for k in kinds]


# ---------------------------------------------------------------------- independent oracles
FREE = (None, None)


def lp_velocity(w: np.ndarray, g: np.ndarray, b: np.ndarray):
    """scipy: min -g^T q s.t. W^T q >= b. Returns (status, z, q): status in optimal /
    unbounded / infeasible (feasibility decided separately, so never ambiguous)."""
    n_q = w.shape[0]
    feas = linprog(np.zeros(n_q), A_ub=-w.T, b_ub=-b, bounds=[FREE] * n_q, method="highs")
    if feas.status == 2:
        return "infeasible", None, None
    assert feas.status == 0, feas.message
    res = linprog(-g, A_ub=-w.T, b_ub=-b, bounds=[FREE] * n_q, method="highs")
    if res.status == 0:
        return "optimal", float(res.fun), res.x
    # feasible, so not optimal means unbounded (HiGHS's presolve may say "infeasible" for
    # "infeasible or unbounded"): confirm with a descent ray W^T d >= 0, g^T d > 0 in a box
    ray = linprog(-g, A_ub=-w.T, b_ub=np.zeros(w.shape[1]), bounds=[(-1, 1)] * n_q, method="highs")
    assert ray.status == 0 and -ray.fun > 1e-9, (res.message, ray.message)
    return "unbounded", None, None


def face_ranges(w: np.ndarray, g: np.ndarray, b: np.ndarray, z: float, eps: float = 1e-10) -> np.ndarray:
    """Width of each coordinate of q over the optimal face {W^T q >= b, -g^T q <= z + eps}
    (inf when unbounded): 2 n_q scipy LPs."""
    n_q = w.shape[0]
    a_ub = np.vstack([-w.T, -g[None, :]])
    b_ub = np.concatenate([-b, [z + eps * (1 + abs(z))]])
    widths = np.zeros(n_q)
    for j in range(n_q):
        e = np.zeros(n_q)
        e[j] = 1.0
        lo = linprog(e, A_ub=a_ub, b_ub=b_ub, bounds=[FREE] * n_q, method="highs")
        hi = linprog(-e, A_ub=a_ub, b_ub=b_ub, bounds=[FREE] * n_q, method="highs")
        if lo.status == 3 or hi.status == 3:
            widths[j] = np.inf
            continue
        assert lo.status == 0 and hi.status == 0, (lo.message, hi.message)
        widths[j] = -hi.fun - lo.fun
    return widths


def uniqueness_oracle(w: np.ndarray, g: np.ndarray, b: np.ndarray, z: float) -> bool | None:
    """True (optimal q unique), False (not), None (width in the ambiguous band)."""
    widths = face_ranges(w, g, b, z)
    scale = 1.0 + np.abs(b).max(initial=0.0)
    top = float(widths.max())
    if top <= 1e-6 * scale:
        return True
    if top >= 1e-3 * scale:
        return False
    return None
