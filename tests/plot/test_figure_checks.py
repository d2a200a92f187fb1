"""Every figure rrplane draws passes the checks of tests/figcheck.py: no two texts overlap, no
annotation sits on a curve, no legend covers a curve, every legend entry shows a visible line,
every axes is labelled with its unit.

The figures: each one ``rrplane paper`` writes (collected as the report saves them, so a new
figure of the report is checked without touching this file), one of each public plotting
function of :mod:`rrplane.plot` (a test fails when a new one has no case here), and each one
the gallery's scripts draw. Then the checks are shown to catch the faults they are for, on
figures drawn wrong on purpose.

Reference: the figures' own artists in display coordinates (matplotlib's transforms); no
expected picture.
"""

from __future__ import annotations

import math
import runpy
from pathlib import Path

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")

import figcheck  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402

import rrplane  # noqa: E402
from rrplane import plot as rp  # noqa: E402
from rrplane.paper import write_report  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
GALLERY = sorted((ROOT / "examples" / "gallery").glob("plot_*.py"))
ARM = rrplane.Arm(1.0, 1.0, 1.0, 1.0)
LAW = rrplane.Cycloidal(1.0, 2.0, 2 * math.pi)
T = np.linspace(0.0, 1.0, 201)


@pytest.fixture(scope="module")
def paper_figures(tmp_path_factory):
    """The figures of ``rrplane paper``, drawn, as the report hands them to ``plot.save``."""
    drawn: dict[str, object] = {}
    save = rp.save

    def keep(fig, path, dpi=150):
        fig.set_dpi(dpi)
        drawn[Path(path).name] = fig

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(rp, "save", keep)
        write_report(tmp_path_factory.mktemp("paper"), samples=401, echo=lambda s: None)
    assert rp.save is save
    yield drawn
    plt.close("all")


PAPER_FIGURES = ("fig4_angles.png", "fig5_rates.png", "fig6_accelerations.png",
                 "fig7_torques.png", "fig8_terms.png", "fig9_conclusions.png",
                 "fig9b_conclusions_sweep.png", "fig10_amplitudes.png", "fig11_loads.png")


def test_the_report_draws_the_listed_figures(paper_figures) -> None:
    # a new figure of the report is checked below; add it to the list to name it here
    assert sorted(paper_figures) == sorted(PAPER_FIGURES)


@pytest.mark.parametrize("name", PAPER_FIGURES)
def test_paper_figure(paper_figures, name: str) -> None:
    assert figcheck.problems(paper_figures[name]) == []


# --------------------------------------------------------------------------------------------
# one figure of each plotting function


def _drives_arm():
    d1 = rrplane.Drive(gear=100, rotor_inertia=0.263e-4, efficiency=0.8, torque_max=4.46,
                       speed_max=628.0, torque_rms_max=1.27)
    d2 = rrplane.Drive(gear=50, rotor_inertia=0.139e-4, efficiency=0.8, torque_max=2.23,
                       speed_max=628.0, torque_rms_max=0.637)
    return rrplane.Arm(1.0, 1.0, 1.0, 1.0, drives=(d1, d2)), (d1, d2)


def _motion():
    return rp.plot_motion({"a": LAW.states(T), "b": rrplane.Cycloidal(0.5, 1.0, 2 * math.pi)
                           .states(T)}, T, title="motion")


def _torques():
    return rp.plot_torques({"fixed": rrplane.inverse_dynamics(ARM, rrplane.Platform.fixed(),
                                                              LAW, T),
                            "rotating": rrplane.inverse_dynamics(
                                ARM, rrplane.Platform.rotating(1.0), LAW, T)}, title="torques")


def _terms():
    r = rrplane.inverse_dynamics(ARM, rrplane.Platform.rotating(1.0), LAW, T, frame="platform")
    return rp.plot_torques(r, terms=True)


def _loads():
    rows = {k: rrplane.inverse_dynamics(ARM, p, LAW, T, loads=True) for k, p in
            {"fixed": rrplane.Platform.fixed(), "rotating": rrplane.Platform.rotating(1.0)}
            .items()}
    return rp.plot_loads(rows, title="loads")


def _sweep():
    from rrplane.paper import sweep

    ds = sweep(ARM, A1=np.array([0.5, 1.0]), A2=np.array([2.0]),
               omega=np.linspace(-2.0, 2.0, 9), omega0=(math.pi, 2 * math.pi), samples=101)
    return rp.plot_sweep(ds.sel(A2=2.0), x="omega", y=["M1_peak", "M2_peak"], hue="omega0",
                         col="A1", mark=[1.0], title="sweep")


def _simulation():
    sim = rrplane.simulate(ARM, rrplane.Platform.rotating(1.0), rrplane.Feedforward(LAW), T)
    return rp.plot_simulation(sim, reference=LAW.states(T))


def _operating_points():
    arm, drives = _drives_arm()
    move = rrplane.PointToPoint(A1=1.0, A2=2.0, duration=1.0, profile="poly345")
    fastest = rrplane.min_duration(arm, rrplane.Platform.rotating(1.0), move)
    t = np.linspace(0.0, float(fastest.duration), 301)
    r = rrplane.inverse_dynamics(arm, rrplane.Platform.rotating(1.0), fastest.law, t)
    return rp.plot_operating_points(r, drives, title="operating points")


def _optimal():
    res = rrplane.optimize_motion(ARM, rrplane.Platform.rotating(1.0), A1=1.0, A2=2.0,
                                  duration=1.0, objective="peak", samples=101)
    return rp.plot_optimal(res)


def _arm():
    return rp.plot_arm(ARM, rrplane.Platform.rotating(1.0), LAW, T, at=0.4, axes="inertial")


PLOTS = {
    "plot_motion": _motion,
    "plot_torques": _torques,
    "plot_torques(terms)": _terms,
    "plot_loads": _loads,
    "plot_sweep": _sweep,
    "plot_simulation": _simulation,
    "plot_operating_points": _operating_points,
    "plot_optimal": _optimal,
    "plot_arm": _arm,
}


def test_every_plotting_function_has_a_case() -> None:
    public = {n for n in rp.__all__ if n.startswith("plot_")}
    assert public <= {k.split("(")[0] for k in PLOTS}, public - set(PLOTS)


@pytest.mark.parametrize("name", list(PLOTS))
def test_plot_function_figure(name: str) -> None:
    fig = PLOTS[name]()
    try:
        assert figcheck.problems(fig) == []
    finally:
        plt.close(fig)


# --------------------------------------------------------------------------------------------
# the gallery


@pytest.mark.parametrize("script", GALLERY, ids=[p.stem for p in GALLERY])
def test_gallery_figures(script: Path, tmp_path: Path, monkeypatch, capsys) -> None:
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(plt, "show", lambda *a, **k: None)
    plt.close("all")
    runpy.run_path(str(script), run_name="__main__")
    figs = [plt.figure(n) for n in plt.get_fignums()]
    try:
        assert figs, "the script drew no figure"
        for fig in figs:
            assert figcheck.problems(fig) == [], script.name
    finally:
        plt.close("all")


# --------------------------------------------------------------------------------------------
# the checks catch what they are for


def test_the_checks_catch_each_fault() -> None:
    t = np.linspace(0.0, 1.0, 200)
    fig, ax = plt.subplots(figsize=(5, 3), layout="constrained")
    ax.plot(t, np.sin(6 * t), label="below")
    ax.plot(t, np.sin(6 * t) + 1e-4, label="on top", lw=3)  # hides the first
    ax.plot(t, np.cos(6 * t), label="", lw=0)  # drawn, but as nothing
    ax.axhline(0.0, color="k")
    ax.text(0.5, 0.0, "on the zero line")
    ax.text(0.5, 0.0, "on the zero line too")
    ax.legend(loc="center")  # over the curves
    ax.set_xlabel("t")
    ax.set_ylabel("y (m)")
    found = {c.__name__: c(fig) for c in figcheck.CHECKS}
    assert any("on the zero line" in p for p in found["overlapping_texts"])
    assert any("zero line" in p for p in found["texts_on_lines"])
    assert found["covered_lines"]
    assert any("'below'" in p and "hidden" in p for p in found["invisible_legend_entries"])
    assert found["unlabelled_axes"] == ["axes '': x label 't' names no unit in () or []"]
    plt.close(fig)


def test_crowded_tick_labels_are_caught() -> None:
    fig, ax = plt.subplots(figsize=(3, 1.5), layout="constrained")
    ax.plot([0, 1], [-1e8, 1e8])
    ax.set_yscale("symlog")
    ax.set_yticks([-1e8, -1e4, -1, 0, 1, 1e4, 1e8])
    ax.set_xlabel("t (s)")
    ax.set_ylabel("M (N m)")
    assert any("overlap" in p for p in figcheck.overlapping_texts(fig))
    plt.close(fig)
