"""Old spellings keep working one release (docs/architecture.md, "Names").

Every renamed keyword, attribute, key, TOML entry, CLI option and module path gives the same
bits as its new spelling, with a DeprecationWarning (a warning on stderr for the CLI) that
names the new one; giving both spellings is refused. The expected values are the new
spellings' own results, so each test fails if the old spelling is dropped, remapped to
another parameter, or silently ignored.
"""

from __future__ import annotations

import importlib
import pickle
import subprocess
import sys
import warnings

import numpy as np
import pytest
from cli_runner import run

import rrplane
from rrplane import Arm, Cycloidal, Platform

ARM = Arm(1.0, 0.7, 1.3, 0.6)
LAW = Cycloidal(0.6, -0.8, 2.0)
T = np.linspace(0.0, 1.0, 21)
MU = 3.986004418e14


def _same(a: np.ndarray, b: np.ndarray) -> None:
    np.testing.assert_array_equal(np.asarray(a), np.asarray(b))


def test_central_mu_keyword_attribute_and_pickle() -> None:
    new = Platform(0.001, 6.8e6, (-8.6, 0.0), central_mu=MU, kind="station")
    with pytest.warns(DeprecationWarning, match="central_mu"):
        old = Platform(0.001, 6.8e6, (-8.6, 0.0), gradient_mu=MU, kind="station")
    assert old.central_mu == new.central_mu == MU
    _same(rrplane.inverse_dynamics(ARM, old, LAW, T).M1,
          rrplane.inverse_dynamics(ARM, new, LAW, T).M1)
    with pytest.warns(DeprecationWarning, match=r"Platform\.central_mu"):
        assert new.gradient_mu == MU
    with pytest.raises(rrplane.ParameterError, match="central_mu= only"):
        Platform(0.001, 6.8e6, (-8.6, 0.0), central_mu=MU, gradient_mu=MU)
    # a platform pickled before the rename (its state has gradient_mu) loads as the new one
    state = dict(new.__getstate__())
    state["gradient_mu"] = state.pop("central_mu")
    back = object.__new__(Platform)
    back.__setstate__(state)
    assert back.central_mu == MU
    assert pickle.loads(pickle.dumps(back)).central_mu == MU


def test_central_field_term() -> None:
    station = Platform.station(400e3, field="central")
    r = rrplane.inverse_dynamics(ARM, station, LAW, T, frame="platform")
    assert r.terms is not None and "central_field" in rrplane.TERM_NAMES
    assert "gradient" not in rrplane.TERM_NAMES
    assert np.max(np.abs(r.terms["central_field"].M1)) > 0
    with pytest.warns(DeprecationWarning, match="central_field"):
        _same(r.terms["gradient"].M1, r.terms["central_field"].M1)


def test_sweep_keywords_grid_names_and_toml() -> None:
    grid = {"m2": [1.0, 2.0]}
    new = rrplane.sweep(ARM, Platform.rotating(1.0), LAW, T, grid, dynamics="inverse", window=True)
    with pytest.warns(DeprecationWarning, match="dynamics="):
        old = rrplane.sweep(ARM, Platform.rotating(1.0), LAW, T, grid, kind="inverse", window=True)
    _same(old["M1_peak"].values, new["M1_peak"].values)
    base = Platform(0.001, 6.8e6, (-8.6, 0.0), central_mu=MU)
    new = rrplane.sweep(ARM, base, LAW, T, {"central_mu": [MU, 2 * MU]}, window=True)
    with pytest.warns(DeprecationWarning, match="central_mu"):
        old = rrplane.sweep(ARM, base, LAW, T, {"gradient_mu": [MU, 2 * MU]}, window=True)
    _same(old["M1_peak"].values, new["M1_peak"].values)
    with pytest.raises(rrplane.ParameterError):
        rrplane.sweep(ARM, Platform.fixed(), LAW, T, {}, dynamics="sideways", window=True)

    from rrplane.grid.config import parse_config
    doc_new = {"dynamics": "inverse", "reduce": ["M1_peak"],
               "platform": {"kind": "general", "central_mu": MU, "radius": 6.8e6},
               "grid": {"m2": [1.0, 2.0]}}
    doc_old = {"kind": "inverse", "reductions": ["M1_peak"],
               "platform": {"kind": "general", "gradient_mu": MU, "radius": 6.8e6},
               "grid": {"m2": [1.0, 2.0]}}
    cfg_new = parse_config(doc_new)
    with warnings.catch_warnings(record=True) as seen:
        warnings.simplefilter("always")
        cfg_old = parse_config(doc_old)
    said = " ".join(str(w.message) for w in seen if w.category is DeprecationWarning)
    for spelling in ("'dynamics'", "'reduce'", "'central_mu'"):
        assert spelling in said, said
    assert cfg_old.reduce == cfg_new.reduce == ["M1_peak"]
    assert cfg_old.dynamics == cfg_new.dynamics == "inverse"
    assert cfg_old.platform.central_mu == MU
    with pytest.raises(rrplane.ConfigError, match="'reduce' only"):
        parse_config({**doc_new, "reductions": ["M1_peak"]})
    with pytest.warns(DeprecationWarning, match="SweepConfig.dynamics"):
        assert cfg_new.kind == "inverse"


def test_sampled_sources_interpolation() -> None:
    m = np.sin(T)
    new = rrplane.SampledTorque(T, m, -m, interpolation="cubic")
    with pytest.warns(DeprecationWarning, match="interpolation="):
        old = rrplane.SampledTorque(T, m, -m, kind="cubic")
    assert old.interpolation == new.interpolation == "cubic"
    with pytest.warns(DeprecationWarning, match=r"SampledTorque\.interpolation"):
        assert new.kind == "cubic"
    a = rrplane.simulate(ARM, Platform.fixed(), new, T, q0=(0.1, 0.2), dq0=(0.0, 0.0))
    b = rrplane.simulate(ARM, Platform.fixed(), old, T, q0=(0.1, 0.2), dq0=(0.0, 0.0))
    _same(a.phi2, b.phi2)
    with pytest.raises(rrplane.ParameterError, match="interpolation= only"):
        rrplane.SampledTorque(T, m, -m, interpolation="cubic", kind="cubic")
    with pytest.raises(rrplane.ParameterError, match="interpolation"):
        rrplane.SampledTorque(T, m, -m, interpolation="quadratic")
    with pytest.warns(DeprecationWarning, match="interpolation="):
        drive = rrplane.PlatformTorque(T, m, kind="cubic")
    assert drive.interpolation == "cubic"


def test_kinematics_and_views_take_axes() -> None:
    rot = Platform.rotating(1.0)
    new = rrplane.kinematics(ARM, rot, LAW, T, axes="inertial")
    with pytest.warns(DeprecationWarning, match="axes="):
        old = rrplane.kinematics(ARM, rot, LAW, T, frame="inertial")
    assert new.axes == old.axes == "inertial"
    _same(new.B.x, old.B.x)
    assert not np.array_equal(new.B.x, rrplane.kinematics(ARM, rot, LAW, T).B.x)
    with pytest.warns(DeprecationWarning, match=r"Kinematics\.axes"):
        assert new.frame == "inertial"
    with pytest.raises(rrplane.ParameterError, match="axes"):
        rrplane.kinematics(ARM, rot, LAW, T, axes="sideways")

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from rrplane import plot

    with pytest.warns(DeprecationWarning, match="axes="):
        fig = plot.plot_arm(ARM, rot, LAW, T, at=0.5, frame="inertial", torques=False)
    assert "inertial" in fig.axes[0].get_title()
    plt.close(fig)


def test_cli_old_options_warn_on_stderr(tmp_path) -> None:
    code, _, err = run(["torques", "--platform", "general", "--radius", "6.8e6",
                        "--gradient-mu", str(MU), "--out", str(tmp_path / "old.csv")])
    assert code == 0, err
    assert "--gradient-mu is deprecated: write --central-mu" in err
    code, _, err = run(["torques", "--platform", "general", "--radius", "6.8e6",
                        "--central-mu", str(MU), "--out", str(tmp_path / "new.csv")])
    assert code == 0 and "deprecated" not in err, err
    assert (tmp_path / "old.csv").read_bytes() == (tmp_path / "new.csv").read_bytes()
    code, out, err = run(["animate", "--frame", "inertial", "--out", str(tmp_path / "a.gif"),
                          "--frames", "2", "--samples", "3", "--dpi", "30"])
    assert code == 0, err
    assert "--frame is deprecated: write --axes" in err and "inertial frame" in out


@pytest.mark.parametrize(("old", "new"), sorted(rrplane.MOVED_MODULES.items()))
def test_old_module_paths(old: str, new: str) -> None:
    sys.modules.pop(old, None)
    with pytest.warns(DeprecationWarning, match=new.replace(".", r"\.")):
        module = importlib.import_module(old)
    assert module is importlib.import_module(new)


def test_old_script_path_runs_the_command() -> None:
    done = subprocess.run([sys.executable, "-W", "always::DeprecationWarning", "-m",
                           "rrplane.sweep_cli", "--help"], capture_output=True, text=True,
                          timeout=120)
    assert done.returncode == 0, done.stderr
    assert "rrplane sweep" in done.stderr and "usage" in done.stdout


def test_both_spellings_are_refused_even_when_the_new_one_is_its_default_text() -> None:
    """An explicit new keyword equal to its default (``interpolation="linear"``) beside the
    old one is two answers, not the old one: refused, never dropped (Python interns the
    literal, so the default is told apart by an object of its own)."""
    m = np.sin(T)
    calls = [
        lambda: rrplane.SampledTorque(T, m, -m, interpolation="linear", kind="cubic"),
        lambda: rrplane.PlatformTorque(T, m, interpolation="linear", kind="cubic"),
        lambda: rrplane.sweep(ARM, Platform.rotating(1.0), LAW, T, {"m2": [1.0]},
                              dynamics="inverse", kind="forward", window=True),
        lambda: rrplane.kinematics(ARM, Platform.rotating(1.0), LAW, T, axes="platform",
                                   frame="inertial"),
    ]
    for call in calls:
        with pytest.raises(rrplane.ParameterError, match="only"):
            call()
    # the defaults come back as plain text
    assert type(rrplane.SampledTorque(T, m, -m).interpolation) is str
    assert type(rrplane.kinematics(ARM, Platform.fixed(), LAW, T).axes) is str

