"""``quasigrasp analyze FILE``: a readable report, or one JSON object with --json."""

from __future__ import annotations

import json

import click

from ...analysis import GraspAnalysis
from ...analysis import analyze as run_analysis
from ...files.grasp_file import load_grasp
from ...report import falling_rows, fmt, fmt_vec, render_friction, table

__all__ = ["analyze", "render_report"]


def render_report(result: GraspAnalysis, name: str = "") -> str:
    """The human-readable report of ``analyze``."""
    g = result.grasp
    fc, sfc, mo = result.form, result.strong, result.motion
    out = [f"grasp {name}: {'planar' if g.n_q == 3 else 'spatial'}, n_q = {g.n_q}, n_c = {g.n_c}, "
           f"rank W_n = {fc.rank}"]
    out.append("")
    out.append(f"closure: {result.closure.replace('_', ' ')}")
    out.append("")
    out.append(table(["form closure (eq 25-28)", ""], [
        ["form closure", fc.form_closure],
        ["measure d", fc.measure],
        *([["measure d (exact)", _ratio(fc.exact_measure)]] if fc.exact else []),
        ["LP optimum", fc.lp_measure],
        ["null intensities", fmt_vec(fc.null_intensities)],
        ["unprevented twist", fmt_vec(fc.certificate)],
        ["why", fc.message],
    ]))
    out.append("")
    out.append(table(["strong force closure (eq 37-39)", ""], [
        ["strong force closure", sfc.strong_force_closure],
        ["LP (37) objective", sfc.objective if sfc.lp_feasible else "infeasible in the box (28)"],
        *([["LP (37) objective (exact)", _ratio(sfc.exact_objective)]] if sfc.exact else []),
        ["null intensities", fmt_vec(sfc.null_intensities)],
        ["c_row = -W^+ g_ext", fmt_vec(sfc.row_intensities)],
        ["squeezable contacts", str([i for i, s in enumerate(sfc.squeezable) if s])],
        ["two-stage measure", sfc.measure],
        ["why", sfc.message],
    ]))
    out.append("")
    rows = [["status", mo.status.value]]
    if mo.object_velocity is not None:
        rows.append(["object velocity q_dot", fmt_vec(mo.object_velocity)])
        rows.append(["tie-break", mo.velocity_tie_break])
        rows.append(["power -g^T q_dot", mo.power])
        rows.append(["hand power (J theta_dot)^T c", mo.hand_power])
        rows.append(["active contacts", str(list(mo.active_contacts))])
        if mo.free_directions is not None:
            rows.append(["free directions (eq 43)", "; ".join(fmt_vec(c) for c in mo.free_directions.T)])
        rows.append(["Corollary 5.2 (g_ext _|_ N(W_ac^T))", mo.corollary_5_2])
        rows.append(["active contacts independent (Cor 5.3)", mo.active_contacts_independent])
    if mo.unstable_twist is not None:
        rows.append(["falling twist", fmt_vec(mo.unstable_twist)])
    if mo.crushing_intensities is not None:
        rows.append(["crushing intensities", fmt_vec(mo.crushing_intensities)])
    rows += falling_rows(mo)
    if result.second_order is not None:
        ho = result.second_order
        rows.append(["second order", ho if isinstance(ho, str) else
                     f"{ho.resolution} (Hessian eigenvalues {fmt_vec(ho.eigenvalues)})"])
    if mo.message:
        rows.append(["note", mo.message])
    if mo.exact:
        rows.append(["exact", "status decided in exact arithmetic; certificate checked: "
                     + _checked(g, fc, sfc, mo)])
    out.append(table(["motion (eq 13, 3', 15)", ""], rows))
    if mo.contact_modes is not None and mo.contact_forces is not None:
        out.append("")
        fa = result.forces
        crow = []
        for i in range(g.n_c):
            rng = "-" if fa.unique or fa.lower is None else f"[{fmt(fa.lower[i])}, {fmt(fa.upper[i])}]"
            crow.append([i, mo.contact_modes[i], mo.contact_forces[i], rng])
        out.append(table(["contact", "mode", "force c_n", "range (if indeterminate)"], crow))
        out.append(f"forces: {fa.message}")
    sens = result.sensitivity
    if sens.valid:
        out.append(f"sensitivity: {sens.message}")
    if result.friction is not None:
        out += ["", render_friction(result.friction)]
    flagged = [name for name, r in (("form closure", fc), ("strong force closure", sfc), ("motion", mo))
               if r.borderline]
    if flagged:
        out.append("")
        out.append(f"borderline: {', '.join(flagged)} decided within tolerance of the boundary; "
                   "run with --exact for a proof")
    return "\n".join(out)


def _ratio(value: object) -> str:
    """A Fraction as ``p/q`` (abbreviated past 60 characters; --json has every digit)."""
    if value is None:
        return "-"
    text = str(value)
    return text if len(text) <= 60 else f"{text[:28]}...{text[-28:]}"


def _checked(grasp: object, *results: object) -> str:
    from ...exact import CertificateError, check_certificate

    try:
        ok = all(check_certificate(grasp, r) for r in results)
    except CertificateError as exc:
        return f"no ({exc})"
    return "yes" if ok else "no"


@click.command("analyze")
@click.argument("file", type=click.Path(dir_okay=False, path_type=str))
@click.option("--json", "as_json", is_flag=True, help="Print the report as one JSON object.")
@click.option("--engine", type=click.Choice(["highs", "fast", "auto"]), default="highs", show_default=True,
              help="The analysis core interpreted with HiGHS (no compilation: one grasp in about 0.2 s "
                   "from process start), or compiled ('fast', 'auto': loading numba and the compiled core "
                   "costs about 0.7 s per process, paid back over many grasps). Same answers.")
@click.option("--tie-break", type=click.Choice(["auto", "kinetic_energy", "norm", "lp"]), default="auto",
              show_default=True, help="Which q_dot to report when it is not unique.")
@click.option("--second-order", type=click.Choice(["object_faces", "hand_faces"]), default=None,
              help="For an indeterminate velocity, check the potential energy to second order, the contacts "
                   "being flat object faces on hand points (object_faces) or object vertices on flat hand faces.")
@click.option("--exact", is_flag=True,
              help="Decide form closure, strong force closure and the motion status in exact rational "
                   "arithmetic on the file's numbers (decimal strings such as \"0.1\" taken literally), with "
                   "certificates (in --json as p/q strings).")
@click.option("--max-contacts", type=click.IntRange(min=1), default=None,
              help="Refuse a grasp of more contacts than this, with one line (default 200,000: "
                   "quasigrasp.closure.size.MAX_CONTACTS).")
def analyze(file: str, as_json: bool, engine: str, tie_break: str, second_order: str | None, exact: bool,
            max_contacts: int | None) -> None:
    """Closure, motion, contact modes and forces of the grasp in FILE (JSON or YAML)."""
    grasp = load_grasp(file)
    result = run_analysis(grasp, engine=engine, tie_break=tie_break, second_order=second_order, exact=exact,
                          max_contacts=max_contacts)
    if as_json:
        click.echo(json.dumps(result.to_dict(), indent=2, allow_nan=False, default=_json_default))
    else:
        click.echo(render_report(result, file))


def _json_default(value: object) -> object:
    import numpy as np

    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"not JSON serialisable: {type(value).__name__}")
