"""conclusions.md states only what the analysis computed: perturbed findings change the text.

The findings come from rrplane itself (:func:`rrplane.paper.analyse` on a small sweep of
:func:`rrplane.inverse_dynamics`); these tests do not check the physics
(tests/cli/test_commands.py checks the report's numbers against the API) but that every verdict
and number of the text follows the :class:`~rrplane.paper.Findings` it is given: change a
number and the sentence changes with it.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rrplane import paper
from rrplane.paper import conclusions

OMEGA0 = 2 * math.pi
STATION = dict(altitude=400e3, omega=0.00113, vs_fixed=1e-3, vs_fixed_rel=5e-5,
               origin_plus_gravity=5e-15, field_peak=15.0)


@pytest.fixture(scope="module")
def sweep_ds():
    return paper.sweep(paper.paper_arm(), A1=np.array([0.5, 1.0, 1.5]),
                       A2=np.array([1.0, 1.5, 2.0, 2.5]),
                       omega=np.array([-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0]),
                       omega0=(math.pi, OMEGA0), samples=101)


@pytest.fixture(scope="module")
def findings(sweep_ds) -> paper.Findings:
    return paper.analyse(sweep_ds, paper.paper_thresholds(paper.paper_arm(), OMEGA0, points=41),
                         1.5e-6)


def text(f: paper.Findings, **station: float) -> str:
    return paper.conclusions_markdown(f, OMEGA0, {**STATION, **station})


def co_bullet(t: str) -> str:
    """The verdict's bullet on the rate with the platform turning with the arm."""
    return t.split("with the platform turning with the arm")[1].split("Against the arm")[0]


def with_rate(f: paper.Findings, key: tuple[str, str], **changes: object) -> paper.Findings:
    rate = [dataclasses.replace(s, **changes) if (s.torque, s.sense) == key else s
            for s in f.rate]
    return dataclasses.replace(f, rate=rate)


def test_the_diagonal_change_is_the_largest_change_on_a1_equal_a2(sweep_ds, findings) -> None:
    ds = sweep_ds
    worst = 0.0
    for a in (1.0, 1.5):
        for k in ("M1_peak", "M2_peak"):
            v = ds[k].sel(A1=a, A2=a).values  # (omega0, omega)
            worst = max(worst, float(np.max(np.abs(v / v[:, [3]] - 1.0))))
    assert findings.diagonal_change == worst


def test_sampling_error_vanishes_when_the_instants_are_the_same() -> None:
    arm = paper.paper_arm()
    assert paper.sampling_error(arm, OMEGA0, samples=101, factor=1) == 0.0
    assert paper.sampling_error(arm, OMEGA0, samples=101, factor=4) > 0.0


@settings(max_examples=20, deadline=None)
@given(x=st.one_of(st.just(0.0), st.floats(1e-15, 1.0)))
def test_the_scaling_claim_follows_the_scaling_error(findings, x: float) -> None:
    t = text(dataclasses.replace(findings, scaling_error=x))
    holds = x <= conclusions.EQUAL
    assert ("The sweep bears it out" in t) == holds
    assert ("does not bear it out" in t) == (not holds)
    assert ("set by ω/ω0 alone" in t) == holds
    assert f"{x:.1e}" in t


def test_the_diagonal_claim_follows_the_diagonal_change(findings) -> None:
    t = text(dataclasses.replace(findings, diagonal_change=0.0))
    assert "it vanishes for A1 = A2 (to 0.0e+00)" in t
    t = text(dataclasses.replace(findings, diagonal_change=0.3))
    assert "it vanishes for A1 = A2" not in t
    assert "by at most 3.0e-01 (relative)" in t
    t = text(dataclasses.replace(findings, diagonal_change=None))
    assert "A1 = A2 (to" not in t and "the statistics over ω leave the diagonal out" in t


def test_the_sampling_sentence_follows_the_sampling_error(findings) -> None:
    assert "changes a peak of the paper's motion by at most 1.5e-06" in text(findings)
    t = text(dataclasses.replace(findings, sampling_error=None))
    assert "times finer" not in t and "resolves" not in t


def test_the_rate_verdict_follows_the_monotone_share(findings) -> None:
    s = next(r for r in findings.rate if (r.torque, r.sense) == ("M2", "co"))
    n = s.combos
    t = text(with_rate(findings, ("M2", "co"), monotone=n, dipping=0, worst=0.0))
    assert f"holds for the motor at A (peak |M2| grows monotonically in {n}/{n} (100.0 %)" in t
    t = text(with_rate(findings, ("M2", "co"), monotone=0, dipping=n, worst=-0.25,
                       recover=None))
    assert (f"fails for the motor at A: peak |M2| grows monotonically in only 0/{n} (0.0 %) of "
            f"the cases and falls below its fixed-platform value in {n}/{n} (100.0 %) "
            "(by up to 25.0 %)") in t
    # the threshold: 90 % of the cases, not one fewer
    need = math.ceil(conclusions.GENERALLY * n)
    assert "holds for the motor at A" in co_bullet(
        text(with_rate(findings, ("M2", "co"), monotone=need)))
    assert "holds for the motor at A" not in co_bullet(
        text(with_rate(findings, ("M2", "co"), monotone=need - 1)))


def test_the_roles_swap_only_when_the_verdicts_do(findings) -> None:
    n = findings.rate[0].combos
    up = dict(monotone=n, dipping=0, worst=0.0, recover=None)
    down = dict(monotone=0, dipping=n, worst=-0.1, recover=None)
    f = findings
    for key, change in ((("M1", "co"), down), (("M2", "co"), up),
                        (("M1", "counter"), up), (("M2", "counter"), down)):
        f = with_rate(f, key, **change)
    t = text(f)
    assert "Against the arm (ω < 0) the roles swap" in t
    assert "The sense of rotation matters" in t
    assert "depends on the motor and the sense of rotation" in t
    g = with_rate(with_rate(f, ("M1", "counter"), **down), ("M2", "counter"), **up)
    t = text(g)
    assert "the roles swap" not in t and "The sense of rotation matters" not in t
    assert "the sense of rotation" not in t.split("## Verdict")[1].split("What holds")[1]


def test_the_paper_example_verdict_follows_the_paper_table(findings) -> None:
    def table(sign: float) -> list[dict[str, float]]:
        return [{**row, "M1_change": sign * 0.01 if row["omega"] > 0 else 0.0}
                for row in findings.paper_table]

    below = dataclasses.replace(findings, paper_table=table(-1.0))
    assert "the conclusion fails for M1 in the paper's own example" in text(below)
    assert "at all of the paper's rates (0.5, 1, 2 rad/s)" in text(below)
    above = dataclasses.replace(findings, paper_table=table(+1.0))
    assert "fails for M1 in the paper's own example" not in text(above)


def test_the_station_sentences_follow_its_numbers(findings) -> None:
    t = text(findings)
    assert "immaterial on the station" in t
    assert "The field and the acceleration of O cancel: their terms peak at 15 N m" in t
    t = text(findings, vs_fixed_rel=0.05, origin_plus_gravity=0.5)
    assert "immaterial" not in t
    assert "do not cancel" in t and "their sum at 5.0e-01 N m" in t
    t = paper.conclusions_markdown(findings, OMEGA0, dict(altitude=400e3, omega=0.00113,
                                                         vs_fixed=1e-3, vs_fixed_rel=5e-5))
    assert "cancel" not in t


def test_mostly_closer_follows_the_counts(findings) -> None:
    rot = [s for s in findings.amplitude if s.regime != "fixed"]
    drops = sum(s.drops for s in rot)
    assert drops > 0  # the small grid has decreases on rotating platforms
    none = [dataclasses.replace(s, closer=0) if s.regime != "fixed" else s
            for s in findings.amplitude]
    t = text(dataclasses.replace(findings, amplitude=none))
    assert f"go the other way, 0/{drops} (0.0 %) of them where the step brings" in t
    every = [dataclasses.replace(s, closer=s.drops) if s.regime != "fixed" else s
             for s in findings.amplitude]
    t = text(dataclasses.replace(findings, amplitude=every))
    assert f"go the other way, mostly where the step brings A1 and A2 closer ({drops}/{drops}" in t


def test_the_small_rate_sentence_names_where_the_largest_change_is(findings) -> None:
    f = dataclasses.replace(findings, small_rate={"M1": (0.001, 0.002, 0.5),
                                                  "M2": (0.003, 0.004, 0.25)},
                            small_rate_ratio={"M1": 7.0, "M2": 0.125})
    t = text(f)
    assert "the largest at A2/A1 = 7 (|M1|) and 0.125 (|M2|)." in t
    assert "the median change of a peak is 0.3 %, the largest 50 % (at A2/A1 = 7)" in t
