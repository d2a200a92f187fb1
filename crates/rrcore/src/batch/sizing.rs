//! Sizing (docs/theory.md §15.7): the shortest duration of a move that both drives allow.
//!
//! A law of duration `T` (a point-to-point move's `duration`, the cycloidal law's period
//! `2 pi / omega0`) is its unit law (`T = 1`) in scaled time: at `tau = t / T` the angles do
//! not depend on `T`, the rates are `u` times and the accelerations `u^2` times the unit
//! law's, `u = 1 / T`. On a platform of constant rate (`W' = 0`, its state the same at every
//! time) a design's motor torques and rotor speeds at the samples `tau_j` are therefore a
//! function of `u` alone: the angles' trigonometry and the field's forces are computed once
//! per design and every trial duration costs one pass of arithmetic over the samples.
//!
//! The margin `m(T)` (the smallest ratio of a limit to its use, as [`super::reduce_drives`])
//! is searched for the shortest `T` with `m(T) >= 1`: bracketing on a geometric grid of
//! durations (from the law's own duration, ratio `2^(1/4)`, looking on past the first
//! infeasible duration for shorter feasible ones), then the Illinois root finder on
//! `ln m(e^x) = 0` in `x = ln T`. Every loop is bounded and polls the [`Stop`] flag.
//!
//! Here: the entry ([`min_duration`]), its options and outputs, and the search; one design's
//! margin as a function of the duration is in `sizing/margin.rs`.

mod margin;

use super::parallel::for_each_chunk_of;
use crate::algorithm::inverse::Trig;
use crate::columns::{ArmColumns, DriveColumns, LawColumns, PlatformColumns};
use crate::error::{try_vec, Error, Result, Stop};
use crate::model::State;
use margin::{design, min_of, Design, Ratios};

/// The limits a sizing compares, in the order of [`SizingOut::margins`].
pub const LIMIT_NAMES: [&str; 6] = [
    "torque_max1",
    "torque_max2",
    "torque_rms_max1",
    "torque_rms_max2",
    "speed_max1",
    "speed_max2",
];

/// [`SizingOut::binding`] of a design on which no limit binds: every duration down to
/// [`FLOOR`] times the law's own meets every limit (nothing limited moves).
pub const NO_BINDING: f64 = -1.0;

/// The shortest duration tried, relative to the law's own (`2^-200`).
pub const FLOOR: f64 = 6.223015277861142e-61;

/// Grid ratio of the bracketing, in duration.
const RATIO: f64 = 1.189_207_115_002_721; // 2^(1/4)

/// Grid steps looked at past an infeasible duration for a shorter feasible one (a factor
/// `2^6` in duration, `2^12` in the inertial torques).
const LOOK_ON: usize = 24;

/// Bracketing steps up from an infeasible start (`2^1000` in duration at most).
const MAX_UP: usize = 4000;

/// Options of [`min_duration`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SizingOptions {
    /// Samples of the move, `tau_j = j / (samples - 1)` (at least 3).
    pub samples: usize,
    /// Iterations of the root finder (at least 1).
    pub max_iter: usize,
    /// Relative tolerance in duration of the root finder (positive).
    pub rtol: f64,
}

impl Default for SizingOptions {
    fn default() -> Self {
        SizingOptions {
            samples: 1001,
            max_iter: 100,
            rtol: 1e-13,
        }
    }
}

impl SizingOptions {
    /// Checks the options.
    pub fn validate(&self) -> Result<()> {
        if self.samples < 3 {
            return Err(Error::parameter(
                "samples",
                self.samples as f64,
                "must be at least 3 (the move's two ends and a point between)",
            ));
        }
        if self.max_iter < 1 {
            return Err(Error::parameter(
                "max_iter",
                self.max_iter as f64,
                "must be at least 1",
            ));
        }
        if !(self.rtol.is_finite() && self.rtol > 0.0) {
            return Err(Error::parameter("rtol", self.rtol, "must be positive"));
        }
        Ok(())
    }
}

/// Output buffers of [`min_duration`], `n` values each.
#[derive(Debug)]
pub struct SizingOut<'a> {
    /// The shortest duration (s); `inf` when no duration meets the limits (the binding limit
    /// is exceeded at rest, by the field, the platform's rotation or friction); 0 when no
    /// limit binds ([`NO_BINDING`]); NaN when the margin at rest is not finite (an extreme
    /// parameter overflowed) or the design's samples could not be allocated.
    pub duration: &'a mut [f64],
    /// Index in [`LIMIT_NAMES`] of the limit that binds (its ratio is the margin);
    /// [`NO_BINDING`] when none does.
    pub binding: &'a mut [f64],
    /// Margin evaluations of the design (bracketing and root finder).
    pub evaluations: &'a mut [f64],
    /// Each limit's ratio to its use at the duration found (`inf`: not limited or not used);
    /// with `duration = inf`, the ratios at rest (the limit as `T -> inf`).
    pub margins: [&'a mut [f64]; 6],
}

/// What one design's search found.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Found {
    duration: f64,
    binding: f64,
    evaluations: usize,
    ratios: Ratios,
}

/// Searches one design (see the module's documentation); `None` when `stop` was raised.
fn search(design: &Design, start: f64, opts: &SizingOptions, stop: &Stop) -> Option<Found> {
    let count = std::cell::Cell::new(0usize);
    let eval = |t: f64| {
        count.set(count.get() + 1);
        design.ratios(1.0 / t)
    };
    let feasible = |r: &Ratios| min_of(r).0 >= 1.0;
    let at_rest = design.ratios(0.0);
    let (m0, i0) = min_of(&at_rest);
    if m0.is_nan() {
        // Not finite at rest: some parameter is extreme enough to overflow.
        return Some(Found {
            duration: f64::NAN,
            binding: i0 as f64,
            evaluations: 1,
            ratios: at_rest,
        });
    }
    if m0 <= 1.0 {
        // The limit is exceeded (or only just met) as the move becomes infinitely slow.
        return Some(Found {
            duration: f64::INFINITY,
            binding: i0 as f64,
            evaluations: 1,
            ratios: at_rest,
        });
    }
    // A feasible start: the law's own duration, doubled until feasible.
    let mut t = start;
    let mut r = eval(t);
    let mut up = 0;
    while !feasible(&r) {
        if stop.raised() {
            return None;
        }
        up += 1;
        if up > MAX_UP {
            // Feasible only as T -> inf (m0 > 1 by a rounding's worth).
            return Some(Found {
                duration: f64::INFINITY,
                binding: i0 as f64,
                evaluations: count.get(),
                ratios: at_rest,
            });
        }
        let before = r;
        t *= 2.0;
        r = eval(t);
        if feasible(&r) && min_of(&r).0.is_infinite() {
            // Nothing limited is used any more at this duration although something was at
            // half of it: the use (tending to 0 as T -> inf, finite at rest: m0 is inf) has
            // vanished in rounding (a rate added to the platform's, say), so the duration the
            // limit needs is beyond what the arithmetic resolves. Reported as unmeetable, with
            // the ratios at the last duration that resolved the use.
            let (_, i) = min_of(&before);
            return Some(Found {
                duration: f64::INFINITY,
                binding: i as f64,
                evaluations: count.get(),
                ratios: before,
            });
        }
    }
    // Down the grid: the shortest feasible grid duration whose next is infeasible, looking
    // on LOOK_ON steps past each infeasible one.
    let floor = start * FLOOR;
    let (mut hi, mut r_hi) = (t, r);
    let mut lo: Option<f64> = None;
    let mut since = 0usize;
    let mut tt = t;
    loop {
        if stop.raised() {
            return None;
        }
        tt /= RATIO;
        if tt < floor {
            break;
        }
        let rr = eval(tt);
        if feasible(&rr) {
            (hi, r_hi, lo, since) = (tt, rr, None, 0);
        } else {
            if lo.is_none() {
                lo = Some(tt);
            }
            since += 1;
            if since > LOOK_ON {
                break;
            }
        }
    }
    let Some(lo) = lo else {
        return Some(Found {
            duration: 0.0,
            binding: NO_BINDING,
            evaluations: count.get(),
            ratios: r_hi,
        });
    };
    // Illinois on f(x) = ln m(e^x) between x_lo (f < 0) and x_hi (f >= 0).
    let f_of = |r: &Ratios| min_of(r).0.max(1e-300).ln();
    let (mut xl, mut xh) = (lo.ln(), hi.ln());
    let mut fl = f_of(&eval(lo));
    let mut fh = f_of(&r_hi);
    let mut th = hi; // the duration of x_hi as evaluated
    let mut side = 0i8;
    for _ in 0..opts.max_iter {
        if stop.raised() {
            return None;
        }
        if xh - xl <= opts.rtol || fh == 0.0 {
            break;
        }
        let mut x = xh - fh * (xh - xl) / (fh - fl);
        if !(x > xl && x < xh) {
            x = 0.5 * (xl + xh);
        }
        if x <= xl || x >= xh {
            break; // the bracket is down to adjacent doubles
        }
        let tx = x.exp();
        let rx = eval(tx);
        let fx = f_of(&rx);
        if fx >= 0.0 {
            (xh, fh, r_hi, th) = (x, fx, rx, tx);
            if side == 1 {
                fl *= 0.5;
            }
            side = 1;
        } else {
            (xl, fl) = (x, fx);
            if side == -1 {
                fh *= 0.5;
            }
            side = -1;
        }
    }
    let (_, i) = min_of(&r_hi);
    Some(Found {
        duration: th,
        binding: i as f64,
        evaluations: count.get(),
        ratios: r_hi,
    })
}

/// The shortest duration of each design's law (its amplitudes, profile and start pose kept)
/// for which both drives stay within `torque_max`, `speed_max` and `torque_rms_max` over the
/// move, on a platform of constant rate (see the module's documentation).
///
/// # Errors
/// Bad columns or options, a platform whose rate changes in time (`omega_dot`,
/// `spin_duration`), [`Error::Cancelled`] when `stop` is raised.
#[allow(clippy::too_many_arguments)]
pub fn min_duration(
    n: usize,
    arm: &ArmColumns<'_>,
    platform: &PlatformColumns<'_>,
    law: &LawColumns<'_>,
    drives: &DriveColumns<'_>,
    opts: &SizingOptions,
    out: SizingOut<'_>,
    stop: &Stop,
) -> Result<()> {
    opts.validate()?;
    arm.validate(n)?;
    platform.validate(n)?;
    law.validate(n)?;
    drives.validate(n)?;
    crate::columns::check_reach(arm, platform, n)?;
    for b in 0..n {
        let p = platform.get(b);
        for (name, v) in [
            ("omega_dot", p.omega_dot),
            ("spin_duration", p.spin_duration),
        ] {
            if v != 0.0 {
                return Err(Error::Parameter {
                    name: name.into(),
                    value: v,
                    index: Some(b),
                    reason: "sizing needs a platform of constant rate: with a rate that \
                             changes in time the shortest move depends on when it starts",
                });
            }
        }
    }
    let SizingOut {
        duration,
        binding,
        evaluations,
        margins,
    } = out;
    for (name, b) in [("duration", &duration), ("binding", &binding)] {
        super::parallel::check_out(name, b, n)?;
    }
    super::parallel::check_out("evaluations", evaluations, n)?;
    for (name, b) in LIMIT_NAMES.iter().zip(&margins) {
        super::parallel::check_out(name, b, n)?;
    }
    let [r0, r1, r2, r3, r4, r5] = margins;
    let bufs = vec![duration, binding, evaluations, r0, r1, r2, r3, r4, r5];
    let ns = opts.samples;
    // Fallible: `samples` is the caller's, and a huge one must be a MemoryError, not an abort.
    let mut weight: Vec<f64> = try_vec(ns, "the sizing's samples")?;
    weight.extend((0..ns).map(|j| if j == 0 || j + 1 == ns { 0.5 } else { 1.0 } / (ns - 1) as f64));
    let no_memory = std::sync::atomic::AtomicBool::new(false);
    for_each_chunk_of(1, bufs, 0, stop, |b, c| {
        let Some((d, start)) = design(b, arm, platform, law, drives, &weight) else {
            // A design's samples could not be allocated: reported after the loop.
            no_memory.store(true, std::sync::atomic::Ordering::Relaxed);
            c[0][0] = f64::NAN;
            c[1][0] = NO_BINDING;
            return;
        };
        let Some(f) = search(&d, start, opts, stop) else {
            // Stopped (the caller returns Cancelled).
            c[0][0] = f64::NAN;
            c[1][0] = NO_BINDING;
            return;
        };
        c[0][0] = f.duration;
        c[1][0] = f.binding;
        c[2][0] = f.evaluations as f64;
        for (i, v) in f.ratios.iter().enumerate() {
            c[3 + i][0] = *v;
        }
    })?;
    if no_memory.into_inner() {
        // x, tr, central and weight of one design: the State, Trig and [f64; 2] per sample, and
        // the weight.
        let per = std::mem::size_of::<State<f64>>()
            + std::mem::size_of::<Trig<f64>>()
            + 3 * std::mem::size_of::<f64>();
        return Err(Error::Memory {
            bytes: ns.saturating_mul(per),
            what: "the sizing's samples of one design".to_string(),
        });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::margin::unit_law;
    use super::*;
    use crate::model::{Drive, Drives, Law, PointToPoint, Profile};

    /// On a fixed platform without field or friction, torques scale as 1/T^2 and speeds as
    /// 1/T: the shortest duration follows from the margins at T = 1.
    #[test]
    fn fixed_platform_scaling_closed_form() {
        let d = Drives {
            d1: Drive {
                gear: 50.0,
                rotor_inertia: 1e-4,
                torque_max: 2.0,
                speed_max: 300.0,
                torque_rms_max: 1.0,
                ..Drive::default()
            },
            d2: Drive {
                gear: 30.0,
                rotor_inertia: 5e-5,
                torque_max: 1.0,
                speed_max: 400.0,
                torque_rms_max: 0.6,
                ..Drive::default()
            },
        };
        let law = Law::PointToPoint(PointToPoint {
            a1: 1.0,
            a2: 2.0,
            duration: 3.0,
            phi10: 0.2,
            phi20: -0.4,
            accel_fraction: 1.0 / 3.0,
            profile: Profile::ALL[2],
        });
        let arm = crate::model::Arm::homogeneous(1.0, 0.8, 2.0, 1.0);
        let p = crate::model::Platform::default();
        let ns = 201;
        let weight: Vec<f64> = (0..ns)
            .map(|j| if j == 0 || j + 1 == ns { 0.5 } else { 1.0 } / (ns - 1) as f64)
            .collect();
        let (unit, start) = unit_law(law);
        let x: Vec<State<f64>> = (0..ns)
            .map(|j| unit.state(j as f64 / (ns - 1) as f64))
            .collect();
        let design = Design {
            drives: d,
            k: arm.coeffs(),
            p: p.state_at(0.0),
            tr: x.iter().map(|s| Trig::new(s.phi1, s.phi2)).collect(),
            central: vec![[0.0, 0.0]; ns],
            x,
            weight,
        };
        let r1 = design.ratios(1.0);
        // torque ratios scale as T^2, speed ratios as T: the T each needs for ratio 1.
        let need = [
            (1.0 / r1[0]).sqrt(),
            (1.0 / r1[1]).sqrt(),
            (1.0 / r1[2]).sqrt(),
            (1.0 / r1[3]).sqrt(),
            1.0 / r1[4],
            1.0 / r1[5],
        ];
        let want = need.iter().cloned().fold(0.0, f64::max);
        let f = search(
            &design,
            start,
            &SizingOptions::default(),
            &crate::error::NEVER,
        )
        .unwrap();
        assert!(
            (f.duration - want).abs() <= 1e-12 * want,
            "{} {}",
            f.duration,
            want
        );
        let (m, _) = min_of(&f.ratios);
        assert!((1.0..1.0 + 1e-12).contains(&m), "{m}");
    }
}
