"""errata.md: the numerical evidence for the paper's errata (docs/theory.md §11), and its text.

All dynamics come from :func:`rrplane.inverse_dynamics` (platform frame, with terms), including
the gravity gradient the paper neglects on its station.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from .._params import shared_doc
from .._version import __version__
from ..dynamics.inverse import equivalence, inverse_dynamics
from ..model import Arm, Cycloidal, JointStates, Platform
from . import presets
from .cases import _peak
from .presets import _PAPER_DOC, GEO_RADIUS


@shared_doc(**_PAPER_DOC)
def errata_evidence(arm: Arm, law: Cycloidal, t: NDArray, altitude: float) -> dict[str, Any]:
    """The numbers of errata.md, all from inverse_dynamics (platform frame, with terms).

    * D2 of (27): the printed D2 = m2 g_h l2 doubles bar 2's field force, which only enters
      the phi2 equation, so it adds the field's contribution to M2 once more, to M1 and to
      M2: dM1 = dM2 = terms['gravity'].M2. Cross-checked by a second route: the field term of
      an arm whose bar 2 has its centre at B (c2 = l2, so K2 = m2 l2 = printed D2 / g_h),
      minus the field term of the homogeneous arm. Linearity of the field term is checked
      with the station's field doubled.
    * A22 of (6), (11): reading A22 phi''_12 for A22 phi2'' changes Q2 (hence M1 and M2) by
      -A22 phi1''. The API gives A22 phi1'' as the M2 of an auxiliary state (angles and rates
      0, phi1'' = 0, phi2'' = the law's phi1''), where M2 = Q2 = A22 phi2''.
    * B2 of (30): with B2 = K2 R the origin and field terms cancel on the station.
    * Angles/motors: the generalized force of phi1 is Q1 = M1 - M2, not M1.

    {design}

    Returns
    -------
    dict of str to object
        The evidence by name: torque differences (N m), ratios, and the gradient's rows.
    """
    station = presets.station(altitude)
    r = inverse_dynamics(arm, station, law, t, frame="platform")
    assert r.terms is not None
    g = r.terms["gravity"]
    o = r.terms["origin"]
    # route 1: bar 2's share of the field term, once more
    d1 = (g.M2, g.M2)
    # route 2: an arm whose bar 2 has K2 = m2 l2 (centre at B), same bar 1
    arm_b = Arm(arm.l1, arm.l2, arm.m1, arm.m2, c1=arm.c1, c2=arm.l2, J1=arm.J1, J2=arm.J2)
    gb = (inverse_dynamics(arm_b, station, law, t, frame="platform").terms or {})["gravity"]
    d2 = (gb.M1 - g.M1, gb.M2 - g.M2)
    # linearity: the same station with its field doubled
    doubled = Platform(station.omega, station.radius,
                       (2 * station.gravity[0], 2 * station.gravity[1]), kind="general")
    g2 = (inverse_dynamics(arm, doubled, law, t, frame="platform").terms or {})["gravity"]
    rotating = inverse_dynamics(arm, Platform.rotating(float(station.omega)), law, t)
    printed = (r.M1 + d1[0], r.M2 + d1[1])
    fixed = inverse_dynamics(arm, Platform.fixed(), law, t)
    st = law.states(t)
    zero = np.zeros_like(t)
    aux = inverse_dynamics(arm, Platform.fixed(),
                           JointStates(zero, zero, zero, zero, zero, st.ddphi1), t)
    return {
        "g_h": float(-station.gravity[0]),
        "omega_orbit": float(station.omega),
        "radius": float(station.radius),
        "M1_peak": float(_peak(r.M1)),
        "M2_peak": float(_peak(r.M2)),
        "d2_dM1": float(_peak(d1[0])),
        "d2_dM2": float(_peak(d1[1])),
        "d2_routes": float(max(_peak(d1[0] - d2[0]), _peak(d1[1] - d2[1]))),
        "d2_linearity": float(max(_peak(g2.M1 - 2 * g.M1), _peak(g2.M2 - 2 * g.M2))),
        "d2_printed_vs_rotating": float(max(_peak(printed[0] - rotating.M1),
                                            _peak(printed[1] - rotating.M2))),
        "d2_printed_M2_peak": float(_peak(printed[1])),
        "corrected_vs_rotating": float(max(_peak(r.M1 - rotating.M1), _peak(r.M2 - rotating.M2))),
        "origin_peak": (float(_peak(o.M1)), float(_peak(o.M2))),
        "gravity_peak": (float(_peak(g.M1)), float(_peak(g.M2))),
        "origin_plus_gravity": float(max(_peak(o.M1 + g.M1), _peak(o.M2 + g.M2))),
        "a22_dM": float(_peak(aux.M2)),
        "a22_aux_M1_minus_M2": float(_peak(aux.M1 - aux.M2)),
        "fixed_M1_peak": float(_peak(fixed.M1)),
        "fixed_M2_peak": float(_peak(fixed.M2)),
        "q1_peak": float(_peak(fixed.M1 - fixed.M2)),
        "q1_error": float(_peak(fixed.M2)),
        "equivalence_rel": float(equivalence(arm, station, law, t).max_rel),
        "gradient": gradient_rows(arm, law, t, altitude),
    }


@shared_doc(**_PAPER_DOC)
def gradient_rows(arm: Arm, law: Cycloidal, t: NDArray, altitude: float) -> list[dict]:
    """The gravity gradient the paper neglects (section 2.3), at an altitude and on GEO.

    Per orbit (the given altitude and the geostationary orbit): its peak contribution to M1
    and M2 (``terms['central_field']`` of the station with the exact central field, platform
    frame), the peak ``|M1|``, ``|M2|`` of that station, and the ratios of the two
    (``M1_ratio = M1_gradient / M1_peak``).

    {design}

    Returns
    -------
    list of dict
        One row per orbit: ``orbit``, ``radius`` (m), ``omega`` (rad/s), the peaks (N m) and
        the ratios.
    """
    rows = []
    for label, where in ((f"{altitude / 1e3:g} km", dict(altitude=altitude)),
                         ("geostationary", dict(radius=GEO_RADIUS))):
        station = Platform.station(**where, field="central")
        r = inverse_dynamics(arm, station, law, t, frame="platform")
        assert r.terms is not None
        g = r.terms["central_field"]
        row: dict[str, Any] = dict(orbit=label, radius=float(station.radius),
                                   omega=float(station.omega))
        for k in ("M1", "M2"):
            row[f"{k}_gradient"] = float(_peak(getattr(g, k)))
            row[f"{k}_peak"] = float(_peak(getattr(r, k)))
            row[f"{k}_ratio"] = row[f"{k}_gradient"] / row[f"{k}_peak"]
        rows.append(row)
    return rows


def errata_markdown(ev: dict[str, Any], omega0: float, altitude: float) -> str:
    """The text of errata.md from :func:`errata_evidence`.

    Parameters
    ----------
    ev : dict of str to object
        From :func:`errata_evidence`.
    omega0 : float
        The law's frequency (rad/s).
    altitude : float
        The station's altitude (m).

    Returns
    -------
    str
        The markdown page.
    """
    p = ev
    return "\n".join([
        "# Errata of the paper, with numerical evidence",
        "",
        f"Generated by `rrplane paper` (rrplane {__version__}) for the paper's arm and law "
        f"(A1 = 1 rad, A2 = 2 rad, ω0 = {omega0:.4g} rad/s, l = 1 m, m = 1 kg) and the station "
        f"at {altitude / 1e3:g} km (R = {p['radius']:.6g} m, orbital rate "
        f"{p['omega_orbit']:.6g} rad/s, g_h = {p['g_h']:.6g} m/s²). docs/theory.md §11 lists the "
        "corrections; rrplane's core follows the corrected forms. Every number below comes "
        "from `rrplane.inverse_dynamics` (the platform-frame terms); Python only takes "
        "differences and maxima of what it returns.",
        "",
        "## 1. (27): D2 = m2 g_h l2 / 2, not m2 g_h l2",
        "",
        "The centre of AB is at l2/2, so the field's generalized force on φ2 is "
        "−K2 g_h sin φ2 with K2 = m2 l2/2. The printed D2 = m2 g_h l2 doubles it. That force "
        "enters only the φ2 equation (Q2), and M2 = Q2, M1 = Q1 + Q2, so the printed D2 adds "
        "bar 2's field contribution once more to both motors: ΔM1 = ΔM2 = "
        "`terms['gravity'].M2` (the field term is linear in the field, and its M2 column is "
        "bar 2's share alone).",
        "",
        "What was computed (the API cannot double D2 alone, so the error is built from the term "
        "table):",
        "",
        f"- route 1, `terms['gravity'].M2` of the station: peak |ΔM1| = {p['d2_dM1']:.6f} N m, "
        f"peak |ΔM2| = {p['d2_dM2']:.6f} N m (= K2 g_h, as sin φ2 reaches 1 while φ2 runs to "
        "2 rad);",
        "- route 2, the field term of an arm whose bar 2 has its centre at B (c2 = l2, so "
        "K2 = m2 l2 = printed D2/g_h, bar 1 unchanged) minus that of the homogeneous arm: it "
        f"agrees with route 1 to {p['d2_routes']:.1e} N m;",
        f"- linearity: the station with its field doubled gives twice the field term, to "
        f"{p['d2_linearity']:.1e} N m.",
        "",
        f"The station's correct peaks are |M1| = {p['M1_peak']:.6f} N m, |M2| = "
        f"{p['M2_peak']:.6f} N m; the printed D2 would give peak |M2| = "
        f"{p['d2_printed_M2_peak']:.6f} N m, an error of {p['d2_dM2']:.4f} N m "
        f"({100 * p['d2_dM2'] / p['M2_peak']:.0f} % of the true peak |M2|, "
        f"{100 * p['d2_dM1'] / p['M1_peak']:.0f} % of |M1|). It also breaks the paper's own "
        "conclusion that (28) reduces to (11): the corrected station torques equal those of a "
        "platform rotating at the orbital rate to "
        f"{p['corrected_vs_rotating']:.1e} N m, the printed ones differ by "
        f"{p['d2_printed_vs_rotating']:.4f} N m.",
        "",
        "## 2. (30) is labelled B1; it defines B2 = m2 R l2 / 2",
        "",
        "B2 = K2 R is bar 2's coefficient of the origin's acceleration. With it, the origin "
        "and field terms cancel on the station (g_h = ω² R): their peaks are "
        f"{p['origin_peak'][0]:.4f} / {p['origin_peak'][1]:.4f} N m (origin, M1 / M2) and "
        f"{p['gravity_peak'][0]:.4f} / {p['gravity_peak'][1]:.4f} N m (field), their sum "
        f"is at most {p['origin_plus_gravity']:.1e} N m. The label has no numerical effect "
        "once read as B2.",
        "",
        "## 3. (6) and (11): A22 φ''12 reads A22 φ2''",
        "",
        "With absolute angles the mass-matrix entry A22 multiplies φ2''. Reading the relative "
        "acceleration φ2'' − φ1'' instead changes Q2 by −A22 φ1'', hence M1 and M2 by the "
        "same amount. The API gives A22 φ1'' as the M2 of an auxiliary joint state (angles "
        "and rates 0, φ1'' = 0, φ2'' = the law's φ1''), for which M2 = Q2 = A22 φ2'' (and "
        f"Q1 = M1 − M2 = A12 φ2'', peak {p['a22_aux_M1_minus_M2']:.4f} N m, not affected): "
        f"the misprint would cost {p['a22_dM']:.4f} N m on both motors, "
        f"{100 * p['a22_dM'] / p['fixed_M2_peak']:.0f} % of the fixed platform's peak |M2| "
        f"({p['fixed_M2_peak']:.4f} N m).",
        "",
        "## 4. (23): the second line is δ2 L*/δφ2",
        "",
        "A label; no numerical effect.",
        "",
        "## 5. Absolute angles; the motor at A acts on the relative angle",
        "",
        "φ1, φ2 are measured from the platform's x axis. By virtual work (5) the generalized "
        "forces are Q1 = M1 − M2, Q2 = M2. Taking the motor torque at O for Q1 would be wrong "
        f"by M2: on the fixed platform peak |M1| = {p['fixed_M1_peak']:.4f} N m while peak "
        f"|Q1| = {p['q1_peak']:.4f} N m, an error of up to {p['q1_error']:.4f} N m.",
        "",
        "## The two formulations",
        "",
        "The inertial-frame equations and the platform-frame equations with generalized "
        "inertial forces are separate code paths in the core; on the station they agree to "
        f"{p['equivalence_rel']:.1e} of the largest torque (equivalence.csv: every case) — the "
        "paper's \"the two methods lead to identical results\", measured.",
        "",
        *_gradient_section(p["gradient"]),
    ])


def _gradient_section(rows: Sequence[dict]) -> list[str]:
    """errata.md's section on the gravity gradient, from :func:`gradient_rows`."""
    out = [
        "## Gravity gradient (neglected in section 2.3)",
        "",
        "The paper's station field is uniform, g_h = μ/R² toward the Earth over the whole arm. "
        "The exact central field −μ r/|r|³ on every element of each bar "
        "(`Platform.station(..., field=\"central\")`) adds the gravity gradient: to leading "
        "order the tidal torques of Hill's frame, of order 3 ω² J. Its contribution to the "
        "motor torques over the paper's motion is `terms['central_field']` of that station "
        "(platform frame); peak |M| is the station's with the central field, and the ratio is "
        "peak |ΔM| / peak |M| per motor.",
        "",
        "| orbit | R (km) | ω (rad/s) | peak \\|ΔM1\\| (N m) | peak \\|ΔM2\\| (N m) | "
        "peak \\|M1\\| (N m) | peak \\|M2\\| (N m) | ratio M1 | ratio M2 |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        out.append(f"| {r['orbit']} | {r['radius'] / 1e3:.6g} | {r['omega']:.4g} | "
                   f"{r['M1_gradient']:.3e} | {r['M2_gradient']:.3e} | {r['M1_peak']:.6f} | "
                   f"{r['M2_peak']:.6f} | {r['M1_ratio']:.2e} | {r['M2_ratio']:.2e} |")
    worst = max(max(r["M1_ratio"], r["M2_ratio"]) for r in rows)
    out += [
        "",
        f"The neglected term is at most {worst:.1e} of the torques here: for this arm and "
        "motion the paper's uniform field is an excellent approximation. The gradient scales "
        "like ω² = μ/R³ times the arm's inertia, so its share grows for slower motions (whose "
        "torques fall like ω0²) and for larger arms; unlike the uniform field it does not "
        "cancel against the acceleration of O.",
        "",
    ]
    return out
