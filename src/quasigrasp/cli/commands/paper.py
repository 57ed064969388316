"""``quasigrasp paper``: the paper's tables and figures recomputed beside the printed values."""

from __future__ import annotations

import math
from collections.abc import Callable

import click

from ...motion import predict_motion
from ...motion.forces import force_indeterminacy
from ...motion.second_order import resolve_indeterminate
from ...report import fmt, fmt_vec, table
from ...reproduction.experiment import experiment_summary
from ...reproduction.paper import figure_five, figure_four, table_one, table_two
from ...reproduction.study import study_summary
from ...tolerances import DISPLAY_TOLERANCES

__all__ = ["paper", "paper_parts", "paper_report"]


def _table_one_text() -> str:
    rows = table_one()
    body = []
    for r in rows:
        kind = "form" if r.form_closure else "force"
        ok = r.form_closure == r.printed_form_closure and abs(r.d - r.printed_d) <= DISPLAY_TOLERANCES.printed_d
        body.append([fmt(r.alpha), f"{r.printed_d:.3f}", f"{r.d:.3f}" if r.d >= 1e-3 else fmt(r.d, 2),
                     "form" if r.printed_form_closure else "force", kind, "ok" if ok else "DIFFERS"])
    text = table(["alpha", "printed d", "d", "printed closure", "closure", ""], body,
                 title="Table I: quantification of form closure (Example 1)")
    return text + (f"\nform closure begins at alpha = atan(7/4) = {math.atan(7 / 4):.4f}"
                   " (the paper: 1.052); printed 0.020/0.300/0.010 are 0.017/0.298/0.011 exactly")


def _table_two_text() -> str:
    body = []
    for r in table_two():
        close = DISPLAY_TOLERANCES.printed
        ok = (r.closure == r.printed_closure and abs(r.objective - r.printed_objective) <= close
              and all(abs(x - y) <= close for x, y in zip(r.null_intensities, r.printed_null, strict=True)))
        body.append([fmt(r.a), fmt(r.printed_objective), fmt(r.objective), r.printed_closure.replace("_", " "),
                     r.closure.replace("_", " "), fmt_vec(r.printed_null), fmt_vec(r.null_intensities),
                     "ok" if ok else "DIFFERS"])
    return table(["a", "printed obj", "objective", "printed closure", "closure", "printed c_null", "c_null", ""],
                 body, title="Table II: detecting strong force closure (Example 2)")


def _situation(title: str, grasp_text: str, grasp, higher_order: bool = False) -> str:  # type: ignore[no-untyped-def]
    m = predict_motion(grasp)
    fa = force_indeterminacy(grasp, m)
    rows = [["status", m.status.value]]
    if m.object_velocity is not None:
        rows += [["q_dot (" + str(m.velocity_tie_break) + ")", fmt_vec(m.object_velocity)],
                 ["contact forces c_n", fmt_vec(m.contact_forces)],
                 ["active contacts", str(list(m.active_contacts))],
                 ["free directions (eq 43)", "-" if m.free_directions is None else
                  "; ".join(fmt_vec(c) for c in m.free_directions.T)],
                 ["Theorem 2 (first-order stable)", m.status.value == "first_order_stable"],
                 ["Theorem 5 (indeterminate velocity)", m.status.value == "indeterminate"],
                 ["Corollary 5.2 (g_ext _|_ left null space of W_ac)", m.corollary_5_2],
                 ["Corollary 5.3 (active contacts independent => forces unique)",
                  f"{fmt(m.active_contacts_independent)}; forces unique: {fmt(fa.unique)}"]]
        if higher_order and m.status.value == "indeterminate":
            ho = resolve_indeterminate(grasp, m, model="object_faces")
            rows.append(["second order (flat object faces on the contacts)",
                         f"{ho.resolution}; potential-energy Hessian eigenvalues {fmt_vec(ho.eigenvalues)}"])
    else:
        rows += [["Theorem 4 (unstable)", m.status.value == "unstable"]]
        if m.unstable_twist is not None:
            rows.append(["falling twist", fmt_vec(m.unstable_twist)])
    return table([title, grasp_text], rows)


def paper_parts(quick: bool = True) -> list[tuple[str, Callable[[], str]]]:
    """The sections of ``quasigrasp paper``, each as (what it is, a function computing its text)."""
    return [
        ("Table I", _table_one_text),
        ("Table II", _table_two_text),
        ("Fig. 4", lambda: _situation("Fig. 4: box on a palm perpendicular to gravity", "finger pushes left at 0.1",
                                      figure_four(), higher_order=True)),
        ("Fig. 5", lambda: _situation("Fig. 5: V with the centre of gravity below the normals' intersection",
                                      "COG at (0, 0.5), normals meet at (0, 1)", figure_five(0.0),
                                      higher_order=True)),
        ("Fig. 5 variant", lambda: _situation("Fig. 5 variant: centre of gravity beside the intersection",
                                              "COG at (0.2, 0.5)", figure_five(0.2))),
        ("timing experiment", lambda: experiment_summary(quick=quick)),
        ("simulation study", lambda: study_summary(quick=quick)),
    ]


def paper_report(quick: bool = True, progress: Callable[[str], None] | None = None) -> str:
    """Everything ``quasigrasp paper`` prints; ``progress`` is told each section as it starts."""
    texts = []
    for label, compute in paper_parts(quick):
        if progress is not None:
            progress(label)
        texts.append(compute())
    return "\n\n".join(texts)


@click.command("paper")
@click.option("--full", is_flag=True, help="Run the experiment and study at full size (slow).")
def paper(full: bool) -> None:
    """Reproduce Table I, Table II, Figs. 4-5, the timing experiment and the simulation study,
    each beside the paper's printed values."""
    from ..progress import progress_bar, stage_callback

    with progress_bar(len(paper_parts()), "paper", "section") as bar:
        text = paper_report(quick=not full, progress=stage_callback(bar))
    click.echo(text)
