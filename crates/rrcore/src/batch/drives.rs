//! The drive trains in inverse dynamics (docs/theory.md §15): the rotors' generalized forces
//! added to the arm's, then the motor-side torques and the rotors' speeds.
//!
//! A pass of its own after the arm's kernel: the rotors' forces are linear in the joint
//! accelerations and `W'` and need no trigonometry, and a batch without drives runs exactly
//! the code it ran before (bit-identical torques).

use super::inputs::Batch;
use super::inverse::{Frame, TERM_NAMES};
use super::motion::joint_states;
use super::parallel::check_out;
use crate::columns::DriveColumns;
use crate::error::{Error, Result};

/// Output buffers of the drives, each of `n * T` values.
#[derive(Debug)]
pub struct DriveOut<'a> {
    /// Motor-side torque of drive 1 (N m).
    pub tau1: &'a mut [f64],
    /// Motor-side torque of drive 2 (N m).
    pub tau2: &'a mut [f64],
    /// Rotor 1's speed relative to its stator (rad/s).
    pub w1: &'a mut [f64],
    /// Rotor 2's speed relative to its stator (rad/s).
    pub w2: &'a mut [f64],
}

/// The loads' buffers the rotors add to: `Fx, Fy, Mz, M0` and, in the platform frame, the 28
/// term buffers.
pub type RotorLoads<'a, 'b> = (&'a mut [&'b mut [f64]], Option<&'a mut [&'b mut [f64]]>);

/// Names of the drive outputs, in the order of [`DriveOut`].
pub const DRIVE_OUTPUTS: [&str; 4] = ["tau1", "tau2", "w1", "w2"];

/// Adds the rotors' joint torques to the arm's torques `m` (M1, M2, already computed by
/// `frame`) and, in the platform frame, to the `terms` (the mass-matrix part to `relative`,
/// the part in `W'` to `euler`); then fills the motor-side torques and rotor speeds.
///
/// With `loads` (the arm's `Fx, Fy, Mz, M0` and, in the platform frame, their 28 term
/// buffers, already computed), the rotors' share of the loads is added (docs/theory.md
/// §15.8): the force is unchanged (the rotors' masses are the bars'), `Mz` loses and `M0`
/// gains the rate of the rotors' spin angular momentum `J1 Omega1' + J2 Omega2'` (the part in
/// the bars' accelerations to `relative`, the part in `W'` to `euler`).
pub fn apply_drives(
    batch: &Batch<'_>,
    drives: &DriveColumns<'_>,
    frame: Frame,
    m: [&mut [f64]; 2],
    terms: Option<&mut [&mut [f64]]>,
    out: DriveOut<'_>,
    loads: Option<RotorLoads<'_, '_>>,
) -> Result<()> {
    let n = batch.motion.n;
    drives.validate(n)?;
    let len = batch.motion.samples();
    for (name, b) in DRIVE_OUTPUTS
        .iter()
        .zip([&out.tau1, &out.tau2, &out.w1, &out.w2])
    {
        check_out(name, b, len)?;
    }
    let [m1, m2] = m;
    check_out("M1", m1, len)?;
    check_out("M2", m2, len)?;
    let mut x: Vec<Vec<f64>> = (0..6).map(|_| vec![0.0; len]).collect();
    {
        let [a, b, c, d, e, f] = &mut x[..] else {
            unreachable!("six state buffers")
        };
        joint_states(&batch.motion, [a, b, c, d, e, f])?;
    }
    let rel = TERM_NAMES.iter().position(|t| *t == "relative");
    let eul = TERM_NAMES.iter().position(|t| *t == "euler");
    let (Some(rel), Some(eul)) = (rel, eul) else {
        unreachable!("the platform frame has a relative and an euler term")
    };
    let mut terms = match (frame, terms) {
        (Frame::Platform, Some(t)) => {
            if t.len() != 2 * TERM_NAMES.len() {
                return Err(Error::Shape {
                    name: "terms".into(),
                    got: t.len(),
                    expected: (2 * TERM_NAMES.len()).to_string(),
                });
            }
            Some(t)
        }
        _ => None,
    };
    let (mut load_bufs, mut load_terms) = match loads {
        Some((l, t)) => {
            for (name, b) in super::inverse::LOAD_NAMES.iter().zip(l.iter()) {
                check_out(name, b, len)?;
            }
            if l.len() != 4 {
                return Err(Error::Shape {
                    name: "loads".into(),
                    got: l.len(),
                    expected: "4".into(),
                });
            }
            let t = match (frame, t) {
                (Frame::Platform, Some(t)) if t.len() == 4 * TERM_NAMES.len() => Some(t),
                (Frame::Platform, Some(t)) => {
                    return Err(Error::Shape {
                        name: "load terms".into(),
                        got: t.len(),
                        expected: (4 * TERM_NAMES.len()).to_string(),
                    })
                }
                _ => None,
            };
            (Some(l), t)
        }
        None => (None, None),
    };
    let nt = batch.motion.t.len();
    for b in 0..n {
        let d = drives.get(b);
        let platform = batch.platform.get(b);
        for j in 0..nt {
            let k = b * nt + j;
            let p = platform.state_at(batch.motion.t[j]);
            // From generalized forces to joint torques: M1 = Q1 + Q2, M2 = Q2.
            let f = d.forces(x[4][k], x[5][k], p.wd).joint_torques();
            let (rm, em) = (f.relative, f.euler);
            m1[k] += rm[0] + em[0];
            m2[k] += rm[1] + em[1];
            if let Some(t) = terms.as_mut() {
                t[2 * rel][k] += rm[0];
                t[2 * rel + 1][k] += rm[1];
                t[2 * eul][k] += em[0];
                t[2 * eul + 1][k] += em[1];
            }
            if let Some(l) = load_bufs.as_mut() {
                // The rotors' spin angular momentum changes at J1 Omega1' + J2 Omega2'
                // (docs/theory.md §15.8): Mz = index 2, M0 = index 3 of LOAD_NAMES.
                let [rel_l, eul_l] = d.spin_rates(x[4][k], x[5][k], p.wd);
                l[2][k] -= rel_l + eul_l;
                l[3][k] += rel_l + eul_l;
                if let Some(t) = load_terms.as_mut() {
                    t[4 * rel + 2][k] -= rel_l;
                    t[4 * rel + 3][k] += rel_l;
                    t[4 * eul + 2][k] -= eul_l;
                    t[4 * eul + 3][k] += eul_l;
                }
            }
            let w = d.rotor_speeds(x[2][k], x[3][k]);
            let tau = d.motor_torques(m1[k], m2[k], w);
            out.tau1[k] = tau[0];
            out.tau2[k] = tau[1];
            out.w1[k] = w[0];
            out.w2[k] = w[1];
            // Extreme but valid values (a gear of 1e308) can overflow: report the first
            // non-finite output as the arm's kernel does, naming the design and the sample.
            let vals = [m1[k], m2[k], tau[0], tau[1], w[0], w[1]];
            if let Some(buf) = vals.iter().position(|v| !v.is_finite()) {
                const NAMES: [&str; 6] = ["M1", "M2", "tau1", "tau2", "w1", "w2"];
                let at = super::parallel::NonFiniteAt {
                    index: k,
                    buf,
                    value: vals[buf],
                };
                return Err(batch.nonfinite(NAMES[buf], at));
            }
        }
    }
    Ok(())
}

/// [`super::inverse::inverse_dynamics_with_loads_until`] with drive trains: the arm's torques by
/// `frame`, then [`apply_drives`]. Without drives it is exactly the arm's inverse dynamics.
/// With `loads` the rotors' share of the loads is added (docs/theory.md §15.8).
pub fn inverse_dynamics_with_drives_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: super::inverse::InverseOut<'_>,
    loads: Option<super::inverse::LoadsOut<'_>>,
    drives: Option<(&DriveColumns<'_>, DriveOut<'_>)>,
    stop: &crate::error::Stop,
) -> Result<()> {
    let Some((cols, dout)) = drives else {
        return super::inverse::inverse_dynamics_with_loads_until(batch, frame, out, loads, stop);
    };
    cols.validate(batch.motion.n)?;
    let super::inverse::InverseOut { m1, m2, mut terms } = out;
    let arm = super::inverse::InverseOut {
        m1: &mut *m1,
        m2: &mut *m2,
        terms: terms
            .as_mut()
            .map(|t| t.iter_mut().map(|b| &mut **b).collect()),
    };
    let (mut lbufs, mut lterms) = match loads {
        Some(super::inverse::LoadsOut { loads, terms }) => (Some(loads), terms),
        None => (None, None),
    };
    let arm_loads = lbufs.as_mut().map(|l| super::inverse::LoadsOut {
        loads: l.iter_mut().map(|b| &mut **b).collect(),
        terms: lterms
            .as_mut()
            .map(|t| t.iter_mut().map(|b| &mut **b).collect()),
    });
    super::inverse::inverse_dynamics_with_loads_until(batch, frame, arm, arm_loads, stop)?;
    let rotor_loads = lbufs.as_deref_mut().map(|l| (l, lterms.as_deref_mut()));
    apply_drives(
        batch,
        cols,
        frame,
        [m1, m2],
        terms.as_deref_mut(),
        dout,
        rotor_loads,
    )
}

/// Names of [`reduce_drives`]' outputs, in order.
pub const DRIVE_REDUCTIONS: [&str; 7] = [
    "tau1_peak",
    "tau2_peak",
    "tau1_rms",
    "tau2_rms",
    "w1_peak",
    "w2_peak",
    "margin",
];

/// Per-design reductions of the drives' series (each `n * T` values, design-major) over the
/// times `t`: `tau_peak = max |tau|`, `tau_rms = sqrt(int tau^2 dt / (t_last - t_0))` (the
/// trapezoid rule, as [`super::reduce`]), `w_peak = max |w|`, and `margin`, the smallest ratio
/// of a limit to its use over both drives (`torque_max / tau_peak`, `speed_max / w_peak`,
/// `torque_rms_max / tau_rms`; infinite when nothing is limited; below 1: infeasible).
pub fn reduce_drives(
    t: &[f64],
    drives: &DriveColumns<'_>,
    series: [&[f64]; 4],
    out: [&mut [f64]; 7],
) -> Result<()> {
    crate::checks::check_times("t", t, 2)?;
    let nt = t.len();
    let n = series[0].len() / nt;
    for (name, s) in DRIVE_OUTPUTS.iter().zip(series) {
        check_out(name, s, n * nt)?;
    }
    for (name, o) in DRIVE_REDUCTIONS.iter().zip(&out) {
        check_out(name, o, n)?;
    }
    drives.validate(n)?;
    let span = t[nt - 1] - t[0];
    let weight = |j: usize| {
        let left = if j > 0 { t[j] - t[j - 1] } else { 0.0 };
        let right = if j + 1 < nt { t[j + 1] - t[j] } else { 0.0 };
        0.5 * (left + right)
    };
    let [tau1, tau2, w1, w2] = series;
    let [o0, o1, o2, o3, o4, o5, o6] = out;
    for b in 0..n {
        let s = b * nt..(b + 1) * nt;
        let peak = |x: &[f64]| {
            x.iter().fold(0.0f64, |a, v| {
                if v.is_nan() || a.is_nan() {
                    f64::NAN
                } else {
                    a.max(v.abs())
                }
            })
        };
        let rms = |x: &[f64]| {
            let sum: f64 = x.iter().enumerate().map(|(j, v)| weight(j) * v * v).sum();
            (sum / span).sqrt()
        };
        let r = [
            peak(&tau1[s.clone()]),
            peak(&tau2[s.clone()]),
            rms(&tau1[s.clone()]),
            rms(&tau2[s.clone()]),
            peak(&w1[s.clone()]),
            peak(&w2[s]),
        ];
        let d = drives.get(b);
        let ratios = [
            (d.d1.torque_max, r[0]),
            (d.d2.torque_max, r[1]),
            (d.d1.torque_rms_max, r[2]),
            (d.d2.torque_rms_max, r[3]),
            (d.d1.speed_max, r[4]),
            (d.d2.speed_max, r[5]),
        ];
        // A limit over a use of 0 is infinite; an infinite limit never binds.
        let margin = ratios.iter().fold(f64::INFINITY, |m, &(lim, used)| {
            if used.is_nan() {
                f64::NAN
            } else if lim.is_infinite() || used == 0.0 {
                m
            } else {
                m.min(lim / used)
            }
        });
        for (o, v) in [&mut *o0, &mut *o1, &mut *o2, &mut *o3, &mut *o4, &mut *o5]
            .into_iter()
            .zip(r)
        {
            o[b] = v;
        }
        o6[b] = margin;
    }
    Ok(())
}
