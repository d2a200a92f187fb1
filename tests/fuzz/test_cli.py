"""Fuzz of the command line, ``python -m rrplane ...`` in a subprocess (under RLIMIT_AS = 4 GiB):
exit status 0, 1 (runtime failure) or 2 (usage, bad input); a failure is one line on stderr
and never a traceback; a success prints and writes finite numbers only."""

from __future__ import annotations

import argparse

import numpy as np
from hypothesis import strategies as st

from .conftest import draw
from .harness import Case, assert_no_failures, run_cases

NUMBERS = ["nan", "inf", "-inf", "1e400", "1e308", "1e200", "-1", "0", "-0", "1e-300", "abc",
           "", "0x10", "1_000", "10**12", "9" * 30, "5e-324", "1e12"]
SAMPLES = ["1", "0", "-5", "2.5", "1e3", "1000000000000", "9" * 20, "3", "2"]
FLOAT_OPTIONS = ["--omega", "--omega-dot", "--altitude", "--radius", "--A1", "--A2", "--omega0",
                 "--l1", "--l2", "--m1", "--m2", "--t-end", "--phi10", "--phi20", "--duration",
                 "--accel-fraction"]
SIM_OPTIONS = ["--kp", "--kd", "--rtol", "--atol", "--max-step", "--step", "--planned-omega",
               "--planned-altitude"]
PLATFORMS = ["fixed", "rotating", "station", "general"]
OUT = ["{tmp}/a.csv", "{tmp}/nodir/a.csv", "{tmp}", "a.csv", "/proc/rrplane.csv"]
PLOT = ["{tmp}/x.txt", "{tmp}/x", "{tmp}/x.png", "{tmp}/nodir/x.png"]


@st.composite
def _torques(draw_: st.DrawFn) -> list[str]:
    cmd = draw_(st.sampled_from(["torques", "simulate"]))
    argv = [cmd, "--platform", draw_(st.sampled_from(PLATFORMS)),
            "--out", draw_(st.sampled_from(OUT[:1] * 4 + OUT))]
    for _ in range(draw_(st.integers(1, 2))):
        opts = FLOAT_OPTIONS + (SIM_OPTIONS if cmd == "simulate" else [])
        argv += [draw_(st.sampled_from(opts)), draw_(st.sampled_from(NUMBERS))]
    if draw_(st.booleans()):
        argv += ["--samples", draw_(st.sampled_from(SAMPLES))]
    if cmd == "simulate":
        if draw_(st.booleans()):
            argv += ["--method", draw_(st.sampled_from(["rk4", "dopri5"]))]
        if draw_(st.booleans()):
            argv += ["--max-steps", draw_(st.sampled_from(["0", "1", "2.5", "10**30",
                                                           "99999999999999999999"]))]
        if draw_(st.booleans()):
            argv += ["--torque", draw_(st.sampled_from(["tracking", "zero"])),
                     "--kp", "10", "--kd", "2"]
    elif draw_(st.booleans()):
        argv += ["--frame", "platform", "--terms"]
    return argv


FIXED = [
    ["demo", "--samples", "1000000000000"], ["demo", "--omega0", "1e-300"],
    ["demo", "--omega0", "1e300"], ["demo", "--samples", "3"],
    ["equations", "--width", "5"], ["equations", "--platform", "nope"],
    ["paper", "--samples", "1", "--out", "{tmp}/p"], ["nope"], [], ["--version"],
    # issue 12: animate on every platform kind, a point-to-point move, odd dpi and outputs
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3"],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3", "--duration", "0.5",
     "--profile", "trapezoidal"],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3", "--platform", "free",
     "--inertia", "1e-12", "--axes", "inertial"],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3", "--platform", "free",
     "--inertia", "1e12", "--omega", "1e300"],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3", "--dpi", "4"],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3", "--dpi", "1e300"],
    ["animate", "--out", "{tmp}/nodir/a.gif"], ["animate", "--out", "{tmp}/a.mp4", "--frames",
                                                "2", "--samples", "3"],
    ["animate", "--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3", "--t-end", "1e300"],
    ["torques", "--out", "{tmp}/a.csv", "--plot", "{tmp}/x.txt"],
    ["torques", "--out", "{tmp}/a.csv", "--plot", "{tmp}/noext"],
    ["torques", "--out", "{tmp}/a.csv", "--platform", "rotating", "--omega", "1e200"],
    ["torques", "--out", "{tmp}/a.csv", "--A1", "1e300"],
    ["torques", "--out", "{tmp}/a.csv", "--samples", "1000000000000"],
    ["torques", "--out", "{tmp}/a.csv", "--platform", "station", "--altitude", "400"],
    ["simulate", "--out", "{tmp}/a.csv", "--method", "rk4", "--step", "1e-300"],
    ["simulate", "--out", "{tmp}/a.csv", "--samples", "1000000000000"],
    ["simulate", "--out", "{tmp}/a.csv", "--q0", "nan", "0"],
    ["simulate", "--out", "{tmp}/a.csv", "--q0", "-1e-3", "0"],
    # the point-to-point laws (docs/theory.md §14)
    ["torques", "--out", "{tmp}/a.csv", "--duration", "0"],
    ["torques", "--out", "{tmp}/a.csv", "--duration", "1e-300", "--profile", "harmonic"],
    ["torques", "--out", "{tmp}/a.csv", "--profile", "cubic"],
    ["torques", "--out", "{tmp}/a.csv", "--duration", "1", "--omega0", "3"],
    ["torques", "--out", "{tmp}/a.csv", "--profile", "trapezoidal", "--accel-fraction", "0.75"],
    ["torques", "--out", "{tmp}/a.csv", "--accel-fraction", "0"],
    ["simulate", "--out", "{tmp}/a.csv", "--duration", "0.5", "--phi10", "nan"],
    ["simulate", "--out", "{tmp}/a.csv", "--profile", "modified_sine", "--torque", "tracking",
     "--kp", "10", "--kd", "2", "--t-end", "3"],
]

BASE_TOML = """
[arm]
l1 = 1.0
l2 = 1.0
m1 = 1.0
m2 = 1.0
[platform]
kind = "rotating"
omega = 1.0
[t]
count = 21
[grid]
m2 = [0.5, 1.0]
"""
TOMLS = [
    BASE_TOML, BASE_TOML.replace("omega = 1.0", "omega = nan"),
    BASE_TOML.replace("omega = 1.0", "omega = 1e300"),
    BASE_TOML.replace("m2 = [0.5, 1.0]", "omega = [1e200]"),
    BASE_TOML.replace("count = 21", "count = 1000000000000"),
    BASE_TOML.replace("count = 21", "count = 1\nstart = 1.0\nstop = 0.0"),
    BASE_TOML.replace("m2 = [0.5, 1.0]", "payload = [0.0, 1.0]"),
    BASE_TOML.replace("m2 = [0.5, 1.0]", "m2 = []"),
    BASE_TOML.replace("m2 = [0.5, 1.0]", "m2 = {start = 1, stop = 2, num = 0}"),
    "threads = 0\n" + BASE_TOML, "threads = 100000\n" + BASE_TOML,
    "chunk_size = 99999999999999999999\n" + BASE_TOML, "not toml [[[",
    BASE_TOML.replace("l1 = 1.0", "l1 = -1.0"), BASE_TOML.replace("l1 = 1.0", "l1 = true"),
    "dynamics = \"forward\"\n" + BASE_TOML + "[forward]\nmethod = \"rk4\"\nrtol = nan\n",
    BASE_TOML + "[motion]\nprofile = \"cubic\"\n",
    BASE_TOML + "[motion]\nduration = -1.0\n",
    BASE_TOML + "[motion]\nduration = 1.0\naccel_fraction = 0.9\n",
    BASE_TOML + "[motion]\nduration = 1.0\nomega0 = 2.0\n",
    BASE_TOML + "[motion]\nprofile = 3\n",
    BASE_TOML.replace("m2 = [0.5, 1.0]", "profile = [\"poly345\", \"nope\"]")
    + "[motion]\nduration = 1.0\n",
    BASE_TOML.replace("m2 = [0.5, 1.0]", "profile = [\"poly345\", \"harmonic\"]")
    + "[motion]\nduration = 1.0\n",
    BASE_TOML.replace("m2 = [0.5, 1.0]", "duration = [1.0, 2.0]"),
    # issue 12: load reductions (an overflowing drive torque must not pass as a table), a free
    # platform (refused), the platform's inertia swept
    "reduce = [\"F_peak\", \"M0_peak\"]\n[platform]\nkind = \"spin-up\"\nomega = 1.0\n"
    "spin_duration = 0.3\n[t]\ncount = 21\n[grid]\ninertia = [0.0, 1e308]\n",
    "reduce = [\"M0_rms\", \"angular_impulse\", \"nonfinite\"]\nframe = \"platform\"\n"
    "[platform]\nkind = \"general\"\ninertia = 1.0\nomega_dot = 0.5\n[t]\ncount = 21\n[grid]\n"
    "omega_dot = [1.0, 1e308]\n",
    "reduce = [\"F_peak\"]\n[platform]\nkind = \"free\"\ninertia = 2.0\n[t]\ncount = 21\n"
    "[grid]\nl1 = [0.5, 1.0]\n",
    "dynamics = \"forward\"\nreduce = [\"M0_peak\"]\n" + BASE_TOML,
]


def test_cli() -> None:
    argvs = FIXED + draw(_torques(), 20)
    cases = [Case("cli", {"argv": a}, rlimit_as=4 << 30,
                  label=f"cli {a[0] if a else '(none)'}") for a in argvs]
    for text in TOMLS:
        argv = ["sweep", "{tmp}/c.toml", "--out", "{tmp}/s.zarr", "--no-progress"]
        cases.append(Case("cli", {"argv": argv, "files": {"c.toml": text}},
                          rlimit_as=4 << 30, label="cli sweep"))
    assert_no_failures(run_cases(cases, timeout=20.0), "cli")


# --------------------------------------------------------------------------------------------
# every option of every command with extreme values (issue 25 items 9, 11), generated from the
# argparse parsers so that a new option is covered without editing this file

#: Extreme values: huge, negative, NaN, inf, empty, garbage (text, a hex float, a list).
EXTREME = ["1e300", "-1e300", str(2**63), "9" * 30, "-1", "0", "-0", "nan", "inf", "-inf", "",
           " ", "abc", "1e400", "5e-324", "0x10", "1,2", "--", "\x00"]
#: Options to make each command cheap, so that a value it accepts runs in well under a second.
CHEAP: dict[str, list[str]] = {
    "demo": ["--samples", "3"],
    "paper": ["--out", "{tmp}/p", "--samples", "3"],
    "torques": ["--out", "{tmp}/a.csv", "--samples", "3"],
    "simulate": ["--out", "{tmp}/a.csv", "--samples", "3"],
    "animate": ["--out", "{tmp}/a.gif", "--frames", "2", "--samples", "3"],
    "equations": [],
    "sweep": ["{tmp}/c.toml", "--out", "{tmp}/s.zarr", "--no-progress"],
    "size": ["--gear1", "10", "--torque-max1", "50", "--samples", "3"],
    "optimize": ["--maxiter", "1"],
}
#: Values tried per option (drawn from EXTREME by a seeded Generator); commands whose accepted
#: values cost seconds (figures, an optimization) get fewer.
PER_OPTION = {"paper": 1, "animate": 1, "optimize": 1}


def option_cases(seed: int = 25) -> list[list[str]]:
    """For each command and each of its options, argv with that option set to extreme values
    (the others cheap), from the live parsers."""
    from rrplane.cli.app import build_parser

    rng = np.random.default_rng(seed)
    parser = build_parser()
    sub = next(a for a in parser._actions if isinstance(a, argparse._SubParsersAction))
    out: list[list[str]] = []
    for command, p in sub.choices.items():
        assert command in CHEAP, f"new command {command}: give it cheap options in CHEAP"
        for action in p._actions:
            if isinstance(action, argparse._HelpAction):
                continue
            if action.nargs == 0:  # a flag: on, with the cheap options
                out.append([command, *CHEAP[command], action.option_strings[0]])
                continue
            n = PER_OPTION.get(command, 2)
            for value in rng.choice(EXTREME, n, replace=False):
                values = [str(value)] * (action.nargs if isinstance(action.nargs, int) else 1)
                if not action.option_strings:  # the positional (sweep's configuration)
                    out.append([command, *values, *CHEAP[command][1:]])
                else:
                    out.append([command, *CHEAP[command], action.option_strings[0], *values])
    return out


def test_every_option_with_extreme_values() -> None:
    cases = [Case("cli_main", {"argv": a, "files": {"c.toml": BASE_TOML}}, rlimit_as=4 << 30,
                  label=f"cli option {a[0]}") for a in option_cases()]
    assert_no_failures(run_cases(cases, timeout=20.0), "cli options")


def test_chunks_in_the_wrong_place() -> None:
    rng = np.random.default_rng(7)
    attacks = ["copy", "swap", "variable", "sweep", "symlink"]
    cases = [Case("store_placement", {"attack": a, "seed": int(s)}, label=f"store {a}")
             for a in attacks for s in rng.integers(0, 2**31, 6)]
    outcomes = run_cases(cases, timeout=20.0)
    assert_no_failures(outcomes, "store placement")
