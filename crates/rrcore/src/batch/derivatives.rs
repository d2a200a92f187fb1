//! Exact derivatives of the motor torques (and the loads) with respect to the parameters of
//! the arm, the platform and the motion law, by forward-mode dual numbers
//! ([`crate::lanes::dual`], docs/theory.md §16.1-16.3).
//!
//! The generic kernels of [`crate::algorithm`] run once per sample with the scalar type
//! `Dual<K>`: each parameter asked for is an input seeded along its own direction, up to
//! [`MAX_DIRECTIONS`] directions per pass (more names take several passes). The arithmetic is
//! the kernels' own, so the derivatives are exact to rounding; nothing is differenced.
//! Explicit joint states are seeded the same way, each sample's entries along their own
//! directions (docs/theory.md §18).

mod drives;
pub mod outputs;
pub mod params;

use super::inputs::Batch;
use super::inverse::Frame;
use super::parallel::{check_count, check_out, for_each_chunk};
use super::per_sample::state_columns;
use crate::algorithm::inverse::{inertial, platform_terms, Trig};
use crate::algorithm::loads::{self, Bodies};
use crate::columns::{DriveColumns, MotionColumns};
use crate::error::{Error, Result, Stop, NEVER};
use crate::lanes::dual::Dual;
use crate::lanes::real::Real;
use crate::model::{default_centre, platform_state, ArmParams, CycloidalParams, Spin, State};
use drives::{add_drives, check_drive_params, seeded};
use outputs::{output_slots, ALL_OUTPUTS, SAMPLE_LEN};
use params::{Param, MAX_DIRECTIONS, STATE_PARAMS};

/// Writes the derivatives of the motor torques (and with `with_loads` of the loads `Fx Fy Mz
/// M0`) with respect to each parameter of `wrt`, in the formulation `frame`: buffer
/// `d * q + i` (q = `output_slots(with_loads, false).len()`: 2, or 6 with the loads) holds output `i` of [`outputs::DERIVATIVE_NAMES`]
/// differentiated along `wrt[d]`, `n * T` values design-major. A homogeneous bar's default
/// centre and inertia follow its length and mass (`c = l/2`, `J = m l^2/12`), as they do in a
/// sweep. The explicit joint states' names ([`STATE_PARAMS`]) give at every sample the
/// derivative with respect to that sample's own entry (docs/theory.md §18). Refused: a
/// parameter the motion does not have (a law's on explicit joint states, a state's on a law,
/// `omega0` of a point-to-point move, `duration` of the cycloidal law), `altitude` on a
/// platform that is not a uniform-field station, and a central field's gradient. Never
/// cancelled and with no drive trains; [`inverse_derivatives_with_drives_until`] is the call
/// with both.
pub fn inverse_derivatives(
    batch: &Batch<'_>,
    frame: Frame,
    wrt: &[Param],
    with_loads: bool,
    out: Vec<&mut [f64]>,
) -> Result<()> {
    inverse_derivatives_with_drives_until(batch, None, frame, wrt, with_loads, out, &NEVER)
}

/// [`inverse_derivatives`] with the arm's drive trains (docs/theory.md §18.2): the joint
/// torques (and loads) include the rotors, and each direction also has the motor-side
/// torques `tau1 tau2`; buffer `d * q + i` (q = `output_slots(with_loads, true).len()`)
/// holds output [`outputs::output_names`]`(with_loads, drives.is_some())[i]` along `wrt[d]`.
/// The drive parameters `gear rotor_inertia viscous coulomb efficiency` (of joint 1 or 2) can be
/// differentiated then; the efficiency's branch and Coulomb friction's sign are those of the
/// sample's values (their switching surfaces are the derivative's exceptions, §16.1).
pub fn inverse_derivatives_with_drives_until(
    batch: &Batch<'_>,
    drives: Option<&DriveColumns<'_>>,
    frame: Frame,
    wrt: &[Param],
    with_loads: bool,
    out: Vec<&mut [f64]>,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    if let Some(d) = drives {
        d.validate(batch.motion.n)?;
    }
    check_params(batch, wrt)?;
    check_drive_params(wrt, drives)?;
    let len = batch.motion.samples();
    let slots = output_slots(with_loads, drives.is_some());
    let per = slots.len();
    check_count("derivative outputs", out.len(), per * wrt.len())?;
    for buf in &out {
        check_out("derivatives", buf, len)?;
    }
    // Explicit joint states are read once (a law is evaluated in duals, per sample).
    let states = match batch.motion.motion {
        MotionColumns::States(_) => Some(state_columns(batch, len, stop)?),
        _ => None,
    };
    let scan = out.len();
    let job = Job {
        batch,
        frame,
        with_loads,
        states: states.as_deref(),
        drives,
        slots,
    };
    let bad = for_each_chunk(out, scan, stop, |start, bufs| {
        for (g, group) in wrt.chunks(MAX_DIRECTIONS).enumerate() {
            let first = g * MAX_DIRECTIONS * per;
            let bufs = &mut bufs[first..first + group.len() * per];
            match group.len() {
                1 => job.fill::<1>(group, start, bufs),
                2 => job.fill::<2>(group, start, bufs),
                3 | 4 => job.fill::<4>(group, start, bufs),
                _ => job.fill::<MAX_DIRECTIONS>(group, start, bufs),
            }
        }
    })?;
    match bad {
        Some(at) => Err(batch.nonfinite(ALL_OUTPUTS[slots[at.buf % per]], at)),
        None => Ok(()),
    }
}

/// Refuses the parameters this batch has no derivative for.
pub(crate) fn check_params(batch: &Batch<'_>, wrt: &[Param]) -> Result<()> {
    if batch.platform.has_central_field() {
        let mu = batch.platform.central_mu.map_or(0.0, |c| c[0]);
        return Err(Error::parameter(
            "central_mu",
            mu,
            "derivatives through the central field's gravity gradient are not available (use \
             the station's uniform field, field='uniform')",
        ));
    }
    for &p in wrt {
        let why = match (p, &batch.motion.motion) {
            (
                Param::A1
                | Param::A2
                | Param::Phi10
                | Param::Phi20
                | Param::Omega0
                | Param::Duration,
                MotionColumns::States(_),
            ) => Some("is a motion law's parameter: explicit joint states have none"),
            (
                Param::Phi1
                | Param::Phi2
                | Param::Dphi1
                | Param::Dphi2
                | Param::Ddphi1
                | Param::Ddphi2,
                MotionColumns::Cycloidal(_)
                | MotionColumns::PointToPoint(_)
                | MotionColumns::Spline(_),
            ) => Some(
                "is an explicit joint state's entry: a motion law's states are functions of \
                 its parameters (differentiate with respect to those)",
            ),
            (Param::Omega0, MotionColumns::PointToPoint(_) | MotionColumns::Spline(_)) => {
                Some("is the cycloidal law's: a point-to-point move has a duration instead")
            }
            (Param::Duration, MotionColumns::Cycloidal(_)) => {
                Some("is a point-to-point move's: the cycloidal law has omega0 instead")
            }
            _ => None,
        };
        if let Some(why) = why {
            return Err(Error::parameter(p.name(), f64::NAN, why));
        }
        if p == Param::Altitude {
            for b in 0..batch.motion.n {
                let pl = batch.platform.get(b);
                // A uniform-field station: g_h = W^2 R toward the centre, constant rate.
                let ok = pl.radius > 0.0
                    && pl.gy == 0.0
                    && pl.omega_dot == 0.0
                    && pl.spin_duration == 0.0
                    && (pl.gx + pl.omega * pl.omega * pl.radius).abs() <= 1e-9 * pl.gx.abs();
                if !ok {
                    return Err(Error::parameter(
                        "altitude",
                        f64::NAN,
                        "is a station's parameter: the platform is not a station \
                         (Platform.station)",
                    ));
                }
            }
        }
    }
    Ok(())
}

/// What every chunk needs (also the sweep's gradient pass, [`super::reduce_grad`]).
pub(crate) struct Job<'a, 'b> {
    pub(crate) batch: &'a Batch<'b>,
    pub(crate) frame: Frame,
    pub(crate) with_loads: bool,
    /// Explicit joint states of every sample, read once; None reads the batch's own columns
    /// (`T` values shared by every design, or `n * T`).
    pub(crate) states: Option<&'a [Vec<f64>]>,
    pub(crate) drives: Option<&'a DriveColumns<'b>>,
    /// The outputs of [`Job::sample`] the buffers hold, in order.
    pub(crate) slots: &'static [usize],
}

impl Job<'_, '_> {
    /// Fills the buffers of one group of directions for the samples `start ..`.
    #[allow(clippy::needless_range_loop)] // `q` addresses every buffer of the group
    fn fill<const K: usize>(&self, group: &[Param], start: usize, bufs: &mut [&mut [f64]]) {
        let nt = self.batch.motion.t.len();
        let per = self.slots.len();
        let count = bufs[0].len();
        for q in 0..count {
            let i = start + q;
            let (b, j) = (i / nt, i % nt);
            let vals = self.sample::<K>(group, b, j, i);
            for (d, _) in group.iter().enumerate() {
                for (o, &slot) in self.slots.iter().enumerate() {
                    bufs[d * per + o][q] = vals[slot].d[d];
                }
            }
        }
    }

    /// The outputs of design `b` at time `j` (flat sample `i`) in duals seeded by `group`:
    /// those of [`outputs::DERIVATIVE_NAMES`] (the loads zero without `with_loads`), then the joint
    /// rates `dphi1`, `dphi2` (for the motors' powers).
    #[inline(always)]
    pub(crate) fn sample<const K: usize>(
        &self,
        group: &[Param],
        b: usize,
        j: usize,
        i: usize,
    ) -> [Dual<K>; SAMPLE_LEN] {
        let batch = self.batch;
        let nt = batch.motion.t.len();
        let t = batch.motion.t[j];
        let arm = batch.arm.get(b);
        let pl = batch.platform.get(b);
        // Each input: its value plus its seed along every direction that moves it.
        let seed = |v: f64, p: Param| {
            let mut x = Dual::<K>::constant(v);
            for (k, q) in group.iter().enumerate() {
                x.d[k] = if *q == p {
                    1.0
                } else if *q == Param::Altitude {
                    // r = R_E + h, W = sqrt(mu/r^3), g_x = -mu/r^2 (docs/theory.md §16.2).
                    match p {
                        Param::Radius => 1.0,
                        Param::Omega => -1.5 * pl.omega / pl.radius,
                        Param::GravityX => -2.0 * pl.gx / pl.radius,
                        _ => 0.0,
                    }
                } else {
                    0.0
                };
            }
            x
        };
        let cols = &batch.arm;
        let (l1, l2) = (seed(arm.l1, Param::L1), seed(arm.l2, Param::L2));
        let (m1, m2) = (seed(arm.m1, Param::M1), seed(arm.m2, Param::M2));
        let c = Dual::<K>::splat;
        // A default centre or inertia follows the length and mass it is made of.
        let centre = |given: Option<&[f64]>, v, p, l: Dual<K>| match given {
            Some(_) => seed(v, p),
            None => l * c(default_centre(1.0)),
        };
        let inertia = |given: Option<&[f64]>, v, p, m: Dual<K>, l: Dual<K>| match given {
            Some(_) => seed(v, p),
            None => m * l * l / c(12.0),
        };
        let ap = ArmParams {
            l1,
            l2,
            m1,
            m2,
            c1: centre(cols.c1, arm.c1, Param::C1, l1),
            c2: centre(cols.c2, arm.c2, Param::C2, l2),
            j1: inertia(cols.j1, arm.j1, Param::J1, m1, l1),
            j2: inertia(cols.j2, arm.j2, Param::J2, m2, l2),
            payload: seed(arm.payload, Param::Payload),
        };
        let td = c(t);
        let spin = (pl.spin_duration > 0.0).then(|| Spin {
            duration: seed(pl.spin_duration, Param::SpinDuration),
            on: c(1.0),
        });
        let p = platform_state(
            seed(pl.omega, Param::Omega),
            seed(pl.omega_dot, Param::OmegaDot),
            seed(pl.radius, Param::Radius),
            seed(pl.gx, Param::GravityX),
            seed(pl.gy, Param::GravityY),
            spin,
            td,
        );
        // The parameters a point-to-point move and a spline share: amplitudes, start angles,
        // duration.
        let seed_move = |[a1, a2]: [f64; 2], [phi10, phi20]: [f64; 2], duration: f64| {
            (
                [seed(a1, Param::A1), seed(a2, Param::A2)],
                [seed(phi10, Param::Phi10), seed(phi20, Param::Phi20)],
                seed(duration, Param::Duration),
            )
        };
        let x: State<Dual<K>> = match &batch.motion.motion {
            MotionColumns::Cycloidal(law) => {
                let l = law.get(b);
                CycloidalParams {
                    a1: seed(l.a1, Param::A1),
                    a2: seed(l.a2, Param::A2),
                    omega0: seed(l.omega0, Param::Omega0),
                    phi10: seed(l.phi10, Param::Phi10),
                    phi20: seed(l.phi20, Param::Phi20),
                }
                .state(td)
            }
            MotionColumns::PointToPoint(law) => {
                let l = law.get(b);
                let (amp, phi0, d) = seed_move([l.a1, l.a2], [l.phi10, l.phi20], l.duration);
                l.state_of(amp, phi0, d, td)
            }
            MotionColumns::Spline(law) => {
                let l = law.get(b);
                let (amp, phi0, d) = seed_move([l.a1, l.a2], [l.phi10, l.phi20], l.duration);
                l.state_of(amp, phi0, d, td)
            }
            MotionColumns::States(cols) => {
                let s = self.states.unwrap_or(&[]);
                let own = cols.columns();
                // Each sample's own entries are seeded (the Jacobian's diagonal, §18.1); the
                // sweep's pass reads them from the batch's columns (no copy held).
                let at = |k: usize| {
                    let v = match self.states {
                        Some(_) => s.get(k).map_or(f64::NAN, |v| v[i]),
                        None => {
                            let col = own[k].1;
                            col[if col.len() == nt { j } else { i }]
                        }
                    };
                    seed(v, STATE_PARAMS[k])
                };
                State {
                    phi1: at(0),
                    phi2: at(1),
                    dphi1: at(2),
                    dphi2: at(3),
                    ddphi1: at(4),
                    ddphi2: at(5),
                }
            }
        };
        let k = ap.coeffs();
        let tr = Trig::new(x.phi1, x.phi2);
        let m = match self.frame {
            Frame::Inertial => inertial(&k, &p, &x, &tr),
            Frame::Platform => platform_terms(&k, &p, &x, &tr).total(),
        };
        let zero = c(0.0);
        // m1 m2, the loads fx fy mz m0, the motor torques tau1 tau2, and the rates (the
        // sweep's powers need them).
        let mut vals = [
            m.m1, m.m2, zero, zero, zero, zero, zero, zero, x.dphi1, x.dphi2,
        ];
        if self.with_loads {
            let ip = seed(pl.inertia, Param::Inertia);
            let l = match self.frame {
                Frame::Inertial => {
                    let bodies = Bodies {
                        m: [ap.m1, ap.m2, ap.payload],
                        l: [ap.l1, ap.l2],
                        c: [ap.c1, ap.c2],
                        j: [ap.j1, ap.j2],
                    };
                    loads::inertial(&bodies, &p, ip, &x, &tr, [zero; 3])
                }
                Frame::Platform => {
                    loads::platform_terms(&k, ap.mass(), &p, ip, &x, &tr, [zero; 3]).total()
                }
            };
            vals[2..6].copy_from_slice(&[l.fx, l.fy, l.mz, l.m0]);
        }
        if let Some(d) = self.drives {
            add_drives(
                &seeded(&d.get(b), &seed),
                &x,
                p.wd,
                self.with_loads,
                &mut vals,
            );
        }
        vals
    }
}

#[cfg(test)]
#[path = "derivatives_tests.rs"]
pub(super) mod tests;
