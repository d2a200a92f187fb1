"""rrplane.plot: the figures draw the API's numbers, label their axes with units, keep their
labels apart, save to PNGs of the expected size, and do not pick a backend on import.

Reference: rrplane's own data (the figures against the arrays they draw); the physics is
checked against the independent oracles in tests/oracles.
"""

from __future__ import annotations

import math
import subprocess
import sys
from itertools import combinations
from pathlib import Path
from types import SimpleNamespace

import matplotlib
import numpy as np
import pytest

matplotlib.use("Agg")  # the test process has no display; plot.py itself never chooses

import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import image as mpimg  # noqa: E402
from matplotlib.layout_engine import ConstrainedLayoutEngine  # noqa: E402

import rrplane  # noqa: E402
from rrplane import Arm, Cycloidal, Platform, inverse_dynamics  # noqa: E402
from rrplane import paper as report  # noqa: E402
from rrplane import plot as rp  # noqa: E402

ARM = Arm(1.0, 1.0, 1.0, 1.0)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
T = np.linspace(0.0, 1.0, 101)


pytestmark = pytest.mark.usefixtures("close_figures")


def data_axes(fig) -> list:
    """The figure's axes (subfigures included), in drawing order."""
    return list(fig.get_axes())


def assert_laid_out(fig) -> None:
    """Constrained layout; no two panels (with their labels and titles) overlap; everything
    inside the figure."""
    assert isinstance(fig.get_layout_engine(), ConstrainedLayoutEngine)
    fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [ax.get_tightbbox(renderer) for ax in data_axes(fig)]
    page = fig.bbox
    for box in boxes:
        assert box.x0 >= page.x0 - 1 and box.x1 <= page.x1 + 1
        assert box.y0 >= page.y0 - 1 and box.y1 <= page.y1 + 1
    for a, b in combinations(boxes, 2):
        overlap_x = min(a.x1, b.x1) - max(a.x0, b.x0)
        overlap_y = min(a.y1, b.y1) - max(a.y0, b.y0)
        assert overlap_x <= 1 or overlap_y <= 1, (a, b)
    for legend in fig.legends:
        lb = legend.get_window_extent(renderer)
        assert lb.x0 >= page.x0 - 1 and lb.x1 <= page.x1 + 1 and lb.y0 >= page.y0 - 1
        for box in boxes:
            assert min(lb.y1, box.y1) - max(lb.y0, box.y0) <= 1 or \
                min(lb.x1, box.x1) - max(lb.x0, box.x0) <= 1


def test_import_chooses_no_backend() -> None:
    code = ("import sys, rrplane.plot; "
            "print('matplotlib.pyplot' in sys.modules, 'xarray' in sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.stdout.split() == ["False", "False"], proc.stderr


# --------------------------------------------------------------------------------------------
# motion


def test_plot_motion_draws_the_states() -> None:
    st = LAW.states(T)
    fig = rp.plot_motion(st, T)
    axes = data_axes(fig)
    assert len(axes) == 6
    ylabels = [ax.get_ylabel() for ax in axes]
    assert ylabels == [r"$\varphi_1$ (rad)", r"$\varphi_2$ (rad)", r"$\dot\varphi_1$ (rad/s)",
                       r"$\dot\varphi_2$ (rad/s)", r"$\ddot\varphi_1$ (rad/s$^2$)",
                       r"$\ddot\varphi_2$ (rad/s$^2$)"]
    assert axes[4].get_xlabel() == "t (s)"
    for ax, y in zip(axes, (st.phi1, st.phi2, st.dphi1, st.dphi2, st.ddphi1, st.ddphi2)):
        (line,) = ax.get_lines()
        np.testing.assert_array_equal(line.get_xdata(), T)
        np.testing.assert_array_equal(line.get_ydata(), y)
    assert fig.legends == []  # a single series needs no legend
    assert_laid_out(fig)


def test_plot_motion_cases_batches_and_results() -> None:
    batch = Cycloidal(np.array([0.5, 1.0, 1.5]), 2.0, 2 * math.pi).states(T)
    result_like = SimpleNamespace(states=LAW.states(T), t=T)  # e.g. a simulation result
    other = Cycloidal(1.0, 2.5, 2 * math.pi).states(T)
    fig = rp.plot_motion({"paper": LAW.states(T), "batch": batch, "sim": result_like,
                          "other": other}, T, quantities="rates", title="rates")
    axes = data_axes(fig)
    assert len(axes) == 2
    # paper, batch [1] (A1 = 1) and sim are the same series: drawn once, one legend entry
    assert len(axes[0].get_lines()) == 4
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["paper, batch [1], sim (identical)", "batch [0]", "batch [2]", "other"]
    np.testing.assert_array_equal(axes[1].get_lines()[2].get_ydata(), batch.dphi2[2])
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), LAW.states(T).dphi2)
    styles = {(ln.get_color(), str(ln.get_linestyle())) for ln in axes[0].get_lines()}
    assert len(styles) == 4  # curves that merely come close stay distinguishable
    assert_laid_out(fig)


def test_plot_motion_says_when_every_case_is_the_same() -> None:
    cases = {f"case {k}": LAW.states(T) for k in range(5)}
    fig = rp.plot_motion(cases, T)
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["all 5 cases (identical)"]
    assert all(len(ax.get_lines()) == 1 for ax in data_axes(fig))


def test_long_titles_wrap_inside_the_figure() -> None:
    title = " ".join(["a long title that would run off the canvas"] * 6)
    fig = rp.plot_motion(LAW.states(T), T, title=title)
    text = fig._suptitle.get_text()
    assert text.replace("\n", " ") == title and text.count("\n") >= 2
    fig.canvas.draw()
    box = fig._suptitle.get_window_extent(fig.canvas.get_renderer())
    assert box.x0 >= fig.bbox.x0 and box.x1 <= fig.bbox.x1


def test_plot_motion_errors() -> None:
    st = LAW.states(T)
    with pytest.raises(ValueError, match="times"):
        rp.plot_motion(st)
    with pytest.raises(ValueError, match="samples"):
        rp.plot_motion(st, T[:-1])
    with pytest.raises(ValueError, match="quantity"):
        rp.plot_motion(st, T, quantities="jerks")
    with pytest.raises(TypeError, match="JointStates"):
        rp.plot_motion(np.zeros(3), T)


# --------------------------------------------------------------------------------------------
# torques


def test_plot_torques_draws_the_result() -> None:
    r = inverse_dynamics(ARM, Platform.rotating(1.0), LAW, T)
    fig = rp.plot_torques(r)
    axes = data_axes(fig)
    assert [ax.get_ylabel() for ax in axes] == ["$M_1$ (N m)", "$M_2$ (N m)"]
    assert [ax.get_xlabel() for ax in axes] == ["t (s)", "t (s)"]
    np.testing.assert_array_equal(axes[0].get_lines()[0].get_ydata(), r.M1)
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), r.M2)
    assert_laid_out(fig)


def test_plot_torques_several_cases() -> None:
    cases = {"fixed": Platform.fixed(), "spin": Platform.rotating(np.array([1.0, 2.0]))}
    results = {k: inverse_dynamics(ARM, p, LAW, T) for k, p in cases.items()}
    fig = rp.plot_torques(results, title="torques")
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["fixed", "spin [0]", "spin [1]"]
    np.testing.assert_array_equal(data_axes(fig)[1].get_lines()[2].get_ydata(),
                                  results["spin"].M2[1])
    assert_laid_out(fig)


def test_plot_torques_terms_draw_each_term_and_name_the_cancelling_pair() -> None:
    rows = {
        "rotating": inverse_dynamics(ARM, Platform.rotating(2.0), LAW, T, frame="platform"),
        "station": inverse_dynamics(ARM, Platform.station(400e3), LAW, T, frame="platform"),
    }
    fig = rp.plot_torques(rows, terms=True)
    axes = data_axes(fig)
    assert len(axes) == 4
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    # euler vanishes at a constant rate and is left out; legends use the API's term names
    assert labels == ["relative", "transport", "coriolis", "origin", "gravity (field)", "total"]
    titles = [sf._suptitle.get_text() for sf in fig.subfigs]
    # terms zero in a row are named, not drawn (they would hide each other on the zero line)
    assert titles[0] == "rotating\nzero here: transport, origin, gravity"
    # the station's origin and uniform-field terms cancel (docs/theory.md §7.6): said so
    assert titles[1].startswith("station\norigin and gravity cancel (M1: each peaks at")
    names = ("relative", "transport", "coriolis", "origin", "gravity")
    for ax, (r, m) in zip(axes, [(rows["rotating"], "M1"), (rows["rotating"], "M2"),
                                 (rows["station"], "M1"), (rows["station"], "M2")]):
        lines = ax.get_lines()
        total = [ln for ln in lines if ln.get_color() == "black"]
        np.testing.assert_array_equal(total[0].get_ydata(), getattr(r, m))
        # one line per term (no stacked areas whose edges kink where a term changes sign)
        assert not ax.collections
        drawn = [ln for ln in lines if ln.get_color() != "black" and len(ln.get_ydata()) == T.size]
        by_colour = {rp.TERM_COLORS[k]: k for k in names}
        peaks = {k: np.max(np.abs(getattr(r.terms[k], m))) for k in names}
        top = max(np.max(np.abs(getattr(r, m))), *peaks.values())
        # drawn: every term above 0.1 % of the panel's largest (the rest named in the heading)
        assert sorted(by_colour[ln.get_color()] for ln in drawn) == \
            sorted(k for k in names if peaks[k] >= 1e-3 * top)
        for ln in drawn:
            np.testing.assert_array_equal(ln.get_ydata(),
                                          getattr(r.terms[by_colour[ln.get_color()]], m))
    assert_laid_out(fig)


def test_cancelling_pairs_needs_two_large_terms_and_a_small_sum() -> None:
    t = np.linspace(0.0, 1.0, 11)
    big = np.sin(t) * 10.0
    found = rp.torques.cancelling_pairs({"a": big, "b": -big + 1e-3, "c": big})
    assert [(a, b) for a, b, _, _ in found] == [("a", "b"), ("b", "c")]
    assert found[0][2] == pytest.approx(np.max(np.abs(big)), rel=1e-3)
    assert found[0][3] == pytest.approx(1e-3)
    # a sum only ten times below the terms is not a cancellation; two tiny terms are ignored
    assert rp.torques.cancelling_pairs({"a": big, "b": -0.9 * big}) == []
    assert rp.torques.cancelling_pairs({"a": big, "b": 1e-3 * big, "c": -1e-3 * big}) == []


def test_plot_loads_draws_the_loads() -> None:
    rows = {"fixed": inverse_dynamics(ARM, Platform(0.0, 0.0, (0.0, -9.81)), LAW, T, loads=True),
            "spin": inverse_dynamics(ARM, Platform(1.0, 0.5), LAW, T, loads=True)}
    fig = rp.plot_loads(rows, ("F", "M0"), symlog=("M0",), title="loads")
    axes = data_axes(fig)
    assert [ax.get_ylabel() for ax in axes] == ["|F| at O (N)", "$M_0$, drive about the axis (N m)"]
    assert axes[1].get_yscale() == "symlog"
    np.testing.assert_array_equal(axes[0].get_lines()[1].get_ydata(), rows["spin"].loads.F)
    np.testing.assert_array_equal(axes[1].get_lines()[0].get_ydata(), rows["fixed"].loads.M0)
    assert [t.get_text() for t in fig.legends[0].get_texts()] == ["fixed", "spin"]
    assert_laid_out(fig)
    with pytest.raises(rrplane.ParameterError, match="loads=True"):
        rp.plot_loads(inverse_dynamics(ARM, Platform.fixed(), LAW, T))
    with pytest.raises(rrplane.ParameterError, match="quantity"):
        rp.plot_loads(rows, ("P",))


def test_plot_torques_errors() -> None:
    r = inverse_dynamics(ARM, Platform.rotating(1.0), LAW, T)
    with pytest.raises(ValueError, match="frame='platform'"):
        rp.plot_torques(r, terms=True)
    batch = inverse_dynamics(ARM, Platform.rotating(np.array([1.0, 2.0])), LAW, T,
                             frame="platform")
    with pytest.raises(ValueError, match="batch shape"):
        rp.plot_torques(batch, terms=True)
    with pytest.raises(TypeError, match="InverseResult"):
        rp.plot_torques({"x": LAW.states(T)})


# --------------------------------------------------------------------------------------------
# sweeps


@pytest.fixture(scope="module")
def dataset():
    return report.sweep(ARM, A1=np.array([0.5, 1.0]), A2=np.array([1.0, 2.0, 3.0]),
                        omega=np.array([-1.0, 0.0, 1.0, 2.0]),
                        omega0=(math.pi, 2 * math.pi), samples=101)


def test_plot_sweep_draws_the_dataset(dataset) -> None:
    fig = rp.plot_sweep(dataset, x="omega", y=["M1_peak", "M2_peak"], hue="omega0", col="A1",
                        sel={"A2": 2.0}, hline=0.0, vline=0.0, title="sweep")
    axes = data_axes(fig)
    assert len(axes) == 4  # 2 variables x 2 values of A1
    assert axes[0].get_ylabel() == r"peak $|M_1|$ (N m)"
    assert axes[2].get_xlabel() == r"platform rate $\omega$ (rad/s)"
    assert axes[0].get_title() == "$A_1$ = 0.5 rad"
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == [r"$\omega_0$ = 3.142 rad/s", r"$\omega_0$ = 6.283 rad/s"]
    # panel (M2_peak, A1 = 1), second omega0: the dataset's numbers
    data = [ln for ln in axes[3].get_lines() if len(ln.get_xdata()) == 4]
    expected = dataset["M2_peak"].sel(A1=1.0, A2=2.0).isel(omega0=1).values
    np.testing.assert_array_equal(data[1].get_ydata(), expected)
    np.testing.assert_array_equal(data[1].get_xdata(), dataset["omega"].values)
    assert_laid_out(fig)


def test_plot_sweep_scales(dataset) -> None:
    fig = rp.plot_sweep(dataset.sel(A1=1.0, A2=2.0), x="omega", y="M1_peak", hue="omega0",
                        yscale="log")
    assert data_axes(fig)[0].get_yscale() == "log"
    fig = rp.plot_sweep(dataset.sel(A1=1.0, omega0=math.pi), x="A2", y="M2_peak",
                        hue="omega", yscale="symlog", linthresh=0.5)
    assert data_axes(fig)[0].get_yscale() == "symlog"


def test_plot_sweep_marks_values_on_every_line(dataset) -> None:
    cut = dataset.sel(A1=1.0, A2=2.0)
    fig = rp.plot_sweep(cut, x="omega", y="M1_peak", hue="omega0", mark=[1.0, 2.0])
    ax = data_axes(fig)[0]
    dots = [(float(ln.get_xdata()[0]), float(ln.get_ydata()[0])) for ln in ax.get_lines()
            if ln.get_marker() == "o"]
    want = [(w, float(cut["M1_peak"].sel(omega=w).isel(omega0=h)))
            for h in range(2) for w in (1.0, 2.0)]
    assert dots == want
    texts = [t.get_text() for t in ax.texts]
    assert texts == [f"{v:+.2g} N m" for _, v in want]
    with pytest.raises(ValueError, match="mark = 1.5"):
        rp.plot_sweep(cut, x="omega", y="M1_peak", hue="omega0", mark=[1.5])


def test_plot_sweep_errors(dataset) -> None:
    with pytest.raises(ValueError, match="A2"):
        rp.plot_sweep(dataset, x="omega", y="M1_peak", hue="omega0", col="A1")
    with pytest.raises(ValueError, match="no variable"):
        rp.plot_sweep(dataset, x="omega", y="M3_peak")
    with pytest.raises(ValueError, match="not a dimension"):
        rp.plot_sweep(dataset, x="time", y="M1_peak")
    with pytest.raises(ValueError, match="different"):
        rp.plot_sweep(dataset.sel(A1=1.0, A2=2.0), x="omega", y="M1_peak", hue="omega")
    with pytest.raises(ValueError, match="yscale"):
        rp.plot_sweep(dataset.sel(A1=1.0, A2=2.0), x="omega", y="M1_peak", hue="omega0",
                      yscale="cubic")
    with pytest.raises(TypeError, match="xarray.Dataset"):
        rp.plot_sweep({"M1_peak": 1}, x="omega", y="M1_peak")


# --------------------------------------------------------------------------------------------
# files


@pytest.mark.parametrize("dpi", [72, 100])
def test_save_writes_a_png_of_the_figure_size(tmp_path: Path, dpi: int) -> None:
    fig = rp.plot_torques(inverse_dynamics(ARM, Platform.fixed(), LAW, T))
    width, height = fig.get_size_inches()
    path = tmp_path / "fig.png"
    rp.save(fig, path, dpi=dpi)
    img = mpimg.imread(path)
    assert img.shape[:2] == (int(height * dpi), int(width * dpi))  # matplotlib truncates
    assert not plt.fignum_exists(fig.number)  # save closes the figure
