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

from rrplane import Arm, Cycloidal, Platform, inverse_dynamics  # noqa: E402
from rrplane import paper as report  # noqa: E402
from rrplane import plot as rp  # noqa: E402

ARM = Arm(1.0, 1.0, 1.0, 1.0)
LAW = Cycloidal(1.0, 2.0, 2 * math.pi)
T = np.linspace(0.0, 1.0, 101)


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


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
    fig = rp.plot_motion({"paper": LAW.states(T), "batch": batch, "sim": result_like}, T,
                         quantities="rates", title="rates")
    axes = data_axes(fig)
    assert len(axes) == 2
    assert len(axes[0].get_lines()) == 5
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    assert labels == ["paper", "batch [0]", "batch [1]", "batch [2]", "sim"]
    np.testing.assert_array_equal(axes[1].get_lines()[3].get_ydata(), batch.dphi2[2])
    styles = {(ln.get_color(), str(ln.get_linestyle())) for ln in axes[0].get_lines()}
    assert len(styles) == 5  # coinciding curves stay distinguishable
    assert_laid_out(fig)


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


def test_plot_torques_terms_stack_to_the_total() -> None:
    rows = {
        "rotating": inverse_dynamics(ARM, Platform.rotating(2.0), LAW, T, frame="platform"),
        "station": inverse_dynamics(ARM, Platform.station(400e3), LAW, T, frame="platform"),
    }
    fig = rp.plot_torques(rows, terms=True)
    axes = data_axes(fig)
    assert len(axes) == 4
    labels = [t.get_text() for t in fig.legends[0].get_texts()]
    # euler vanishes at a constant rate and is left out; the field is called "field"
    assert labels == ["relative", "transport", "Coriolis", "origin", "field", "total"]
    assert [sf._suptitle.get_text() for sf in fig.subfigs] == ["rotating", "station"]
    for ax, (r, m) in zip(axes, [(rows["rotating"], "M1"), (rows["rotating"], "M2"),
                                 (rows["station"], "M1"), (rows["station"], "M2")]):
        total = [ln for ln in ax.get_lines() if ln.get_color() == "black"]
        np.testing.assert_array_equal(total[0].get_ydata(), getattr(r, m))
        # the stacked bands reach the sum of the positive and of the negative parts
        parts = [getattr(r.terms[k], m) for k in ("relative", "transport", "coriolis",
                                                  "origin", "gravity")]
        up = sum(np.clip(p, 0, None) for p in parts)
        top = max(c.get_paths()[0].vertices[:, 1].max() for c in ax.collections)
        assert top == pytest.approx(up.max(), rel=1e-12)
    assert_laid_out(fig)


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
