"""The typed boundary: the stub python/rrplane/_core.pyi against the built extension module,
and mypy over python/rrplane and examples/ (configured in pyproject.toml's [tool.mypy]).

The stub is checked against the module itself (inspect.signature, the classes' FIELDS), not
against other code of rrplane."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import numpy as np
import pytest

import rrplane
from rrplane import _core
from rrplane.errors import IntegrationError, NonFiniteError, ParameterError

ROOT = Path(__file__).resolve().parents[2]
STUB = ROOT / "python" / "rrplane" / "_core.pyi"
CLASSES = ("ArmColumns", "PlatformColumns", "LawColumns", "StateColumns", "InitialColumns",
           "TorqueColumns")


def _stub() -> ast.Module:
    return ast.parse(STUB.read_text())


def _stub_functions() -> dict[str, ast.FunctionDef]:
    return {n.name: n for n in _stub().body if isinstance(n, ast.FunctionDef)}


def _stub_classes() -> dict[str, ast.ClassDef]:
    return {n.name: n for n in _stub().body if isinstance(n, ast.ClassDef)}


def _stub_constants() -> set[str]:
    return {n.target.id for n in _stub().body
            if isinstance(n, ast.AnnAssign) and isinstance(n.target, ast.Name)
            and not n.target.id.startswith("_")}


def _shape(args: ast.arguments) -> list[tuple[str, str, bool]]:
    """(name, kind, has default) of every parameter of a stub function, in order."""
    pos = [(a.arg, "POSITIONAL_OR_KEYWORD") for a in args.args]
    defaults = [False] * (len(pos) - len(args.defaults)) + [True] * len(args.defaults)
    out = [(n, k, d) for (n, k), d in zip(pos, defaults)]
    out += [(a.arg, "KEYWORD_ONLY", d is not None)
            for a, d in zip(args.kwonlyargs, args.kw_defaults)]
    return out


def test_every_public_name_of_the_module_is_in_the_stub_and_back() -> None:
    runtime = {k for k in vars(_core) if not k.startswith("_")}
    stub = set(_stub_functions()) | set(_stub_classes()) | _stub_constants()
    assert runtime == stub


@pytest.mark.parametrize("name", sorted(_stub_functions()))
def test_stub_signatures_match_the_module(name: str) -> None:
    sig = inspect.signature(getattr(_core, name))
    got = [(p.name, p.kind.name, p.default is not inspect.Parameter.empty)
           for p in sig.parameters.values()]
    assert got == _shape(_stub_functions()[name].args)


@pytest.mark.parametrize("name", CLASSES)
def test_stub_classes_list_the_fields_of_the_module(name: str) -> None:
    init = next(n for n in _stub_classes()[name].body
                if isinstance(n, ast.FunctionDef) and n.name == "__init__")
    fields = [a.arg for a in init.args.kwonlyargs]
    assert fields == list(getattr(_core, name).FIELDS)


def test_stub_constants_have_their_runtime_types() -> None:
    kinds = {"float": float, "int": int, "str": str, "list[str]": list, "bool": bool}
    for node in _stub().body:
        if isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            if node.target.id.startswith("_"):
                continue
            ann = ast.unparse(node.annotation).removeprefix("Final[").removesuffix("]")
            assert isinstance(getattr(_core, node.target.id), kinds[ann]), node.target.id


def test_defaults_come_from_the_core() -> None:
    """The solver's defaults as the core states them (integrate.rs, Tolerances::default)."""
    assert (_core.DEFAULT_RTOL, _core.DEFAULT_ATOL, _core.DEFAULT_MAX_STEPS) == (
        1e-10, 1e-12, 1_000_000)
    sig = inspect.signature(rrplane.simulate)
    assert sig.parameters["rtol"].default == _core.DEFAULT_RTOL
    assert sig.parameters["atol"].default == _core.DEFAULT_ATOL
    assert sig.parameters["max_steps"].default == _core.DEFAULT_MAX_STEPS


def test_a_misspelled_field_is_refused_by_name() -> None:
    one = np.ones(1)
    with pytest.raises(ParameterError, match="j1") as err:
        _core.ArmColumns(l1=one, l2=one, m1=one, m2=one, j1=one)
    assert err.value.name == "arm.j1"
    with pytest.raises(ParameterError, match="missing input arm.m2") as err:
        _core.ArmColumns(l1=one, l2=one, m1=one)
    assert err.value.name == "arm.m2"
    with pytest.raises(ParameterError) as err:
        _core.LawColumns(A1=[1.0], A2=one, omega0=one)
    assert err.value.name == "motion.A1" and err.value.value == [1.0]


def test_core_errors_carry_their_fields() -> None:
    with pytest.raises(ParameterError) as err:
        rrplane.Arm([1.0, -2.0, 1.0], 1.0, 1.0, 1.0)
    assert (err.value.name, err.value.value, err.value.index) == ("l1", -2.0, 1)
    with pytest.raises(ParameterError) as err:
        rrplane.Arm(1.0, 1.0, 1.0, 1.0, payload=-1.0)
    assert (err.value.name, err.value.value, err.value.index) == ("payload", -1.0, None)
    with pytest.raises(ParameterError) as err:
        _core.joint_states(True, _core.LawColumns(A1=np.ones(1), A2=np.ones(1),
                                                  omega0=np.ones(1)), np.zeros(2))
    assert err.value.name == "n" and err.value.value is True


def test_integration_errors_carry_index_and_time() -> None:
    """Two designs, the second with too few steps allowed: the error names it and a time
    inside the interval."""
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0)
    law = rrplane.Cycloidal(1.0, 1.0, 2 * np.pi)
    t = np.linspace(0.0, 1.0, 5)
    with pytest.raises(IntegrationError) as err:
        rrplane.simulate(arm, rrplane.Platform.rotating([0.0, 1.0]), rrplane.Feedforward(law),
                         t, rtol=1e-13, atol=1e-15, max_steps=3)
    assert err.value.index in (0, 1) and 0.0 <= err.value.t < 1.0


def test_nonfinite_errors_carry_design_and_sample() -> None:
    arm = rrplane.Arm(1.0, 1.0, 1.0, 1.0)
    law = rrplane.Cycloidal(1.0, 1.0, 2 * np.pi)
    with pytest.raises(NonFiniteError) as err:
        rrplane.inverse_dynamics(arm, rrplane.Platform.rotating([1.0, 1e200]), law,
                                 np.linspace(0.0, 1.0, 5))
    assert err.value.index == 1 and err.value.name in ("M1", "M2")
    assert isinstance(err.value.sample, int) and isinstance(err.value.t, float)


def test_mypy_finds_no_errors() -> None:
    import mypy.api as api  # a test dependency: missing, this fails (it never skips)
    out, err, status = api.run(["--config-file", str(ROOT / "pyproject.toml"),
                                str(ROOT / "python" / "rrplane"), str(ROOT / "examples")])
    assert status == 0, out + err


def test_column_fields_read_back_as_given() -> None:
    """A field reads back as the very array given; an optional one not given is None."""
    one, two = np.ones(1), np.full(3, 2.0)
    cols = _core.ArmColumns(l1=one, l2=two, m1=one, m2=one)
    assert cols.l2 is two and cols.J1 is None
    with pytest.raises(AttributeError):
        cols.j1  # noqa: B018 (the attribute access is the test)


def test_error_fields_survive_pickling() -> None:
    """Dask moves exceptions between processes by pickle: the fields travel with them."""
    import pickle

    with pytest.raises(ParameterError) as err:
        rrplane.Arm([1.0, -2.0], 1.0, 1.0, 1.0)
    back = pickle.loads(pickle.dumps(err.value))
    assert type(back) is ParameterError and str(back) == str(err.value)
    assert (back.name, back.value, back.index) == ("l1", -2.0, 1)
