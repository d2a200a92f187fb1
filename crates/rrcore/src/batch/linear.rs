//! The sweep's fast path for grids over inertial parameters only: the torques are linear in
//! the base parameters, `M = Y pi` (docs/theory.md §17), so when every design shares the
//! kinematics (one motion, one platform, one `l1`) the regressor is computed once, and each
//! design's torques are four multiply-adds per sample instead of the closed form.
//!
//! The reductions are those of [`crate::batch::reduce`], with the designs in the lanes and the
//! samples summed in time order; they differ from the direct path's only by rounding (`Y pi`
//! against the closed form, and the order of the sums). A design with any non-finite reduction is recomputed by the direct path, so the
//! NaN rules and the `nonfinite` flag are the direct path's exactly.

use super::inputs::Batch;
use super::motion::{joint_states_until, MotionBatch};
use crate::algorithm::inverse::Trig;
use crate::algorithm::regressor::{base_params, rows, BASE};
use crate::columns::MotionColumns;
use crate::error::{try_vec, Result, Stop};
use crate::lanes::real::{Lanes, Real};
use crate::lanes::W;
use crate::model::State;

/// Largest time count of the fast path (its columns stay in cache).
const MAX_TIMES: usize = 1 << 16;

/// The shared regressor of a batch, padded to whole lane blocks (zero rows, zero weights).
pub(crate) struct Linear {
    /// Rows of M1 and of M2, one column per base parameter.
    y: [Vec<f64>; 2 * BASE],
    /// `phi1'` and `phi2' - phi1'`: the powers are `P1 = M1 phi1'`, `P2 = M2 (phi2' - phi1')`.
    rate: [Vec<f64>; 2],
}

/// True when every design of `batch` moves alike on one platform with one `l1`, in a uniform
/// field: the regressor is then shared.
fn shared_kinematics(batch: &Batch<'_>) -> bool {
    let nt = batch.motion.t.len();
    let one = |c: &[f64]| c.len() == 1;
    let opt = |c: Option<&[f64]>| c.is_none_or(one);
    let p = &batch.platform;
    let platform = one(p.omega)
        && one(p.omega_dot)
        && one(p.radius)
        && one(p.gx)
        && one(p.gy)
        && opt(p.spin_duration)
        && opt(p.inertia)
        && p.central_mu.is_none_or(|c| c.iter().all(|&v| v == 0.0));
    let motion = match &batch.motion.motion {
        MotionColumns::Cycloidal(l) => l.omega0.len() == 1 && l.pose_shared(),
        MotionColumns::PointToPoint(l) => l.all_shared(),
        MotionColumns::Spline(l) => l.all_shared(),
        MotionColumns::States(s) => s.columns().iter().all(|(_, c)| c.len() == nt),
    };
    // Not the design count: a sweep's chunks of one design must take the same path as the
    // others (the results are then the same bits whatever the chunk size).
    nt <= MAX_TIMES && one(batch.arm.l1) && platform && motion
}

/// `|x|` per lane (one AND of the sign bit; `max(x, -x)` is two operations and a NaN fix-up).
#[inline(always)]
fn abs(x: Lanes<W>) -> Lanes<W> {
    Lanes(x.0.map(f64::abs))
}

/// The larger of `a` and `b` per lane, by one compare-select (the processor's `max`), not
/// `f64::max`'s NaN rule (three operations): a NaN here is never lost, since every sample's
/// `m1`, `m2`, `p1`, `p2` also enters a sum, which then is NaN too and sends the design to
/// the direct path.
#[inline(always)]
fn peak_of(a: Lanes<W>, b: Lanes<W>) -> Lanes<W> {
    Lanes(std::array::from_fn(|i| {
        if a.0[i] > b.0[i] {
            a.0[i]
        } else {
            b.0[i]
        }
    }))
}

impl Linear {
    /// The shared regressor of `batch`, or None when the designs do not share their
    /// kinematics (see [`shared_kinematics`]).
    pub(crate) fn new(batch: &Batch<'_>, stop: &Stop) -> Result<Option<Linear>> {
        if !shared_kinematics(batch) {
            return Ok(None);
        }
        let t = batch.motion.t;
        let nt = t.len();
        let one = MotionBatch {
            n: 1,
            motion: batch.motion.motion,
            t,
        };
        let mut x: [Vec<f64>; 6] = Default::default();
        for c in x.iter_mut() {
            *c = try_vec(nt, "the shared joint states")?;
            c.resize(nt, 0.0);
        }
        {
            let [a, b, c, d, e, f] = &mut x;
            joint_states_until(&one, [a, b, c, d, e, f], stop)?;
        }
        let padded = nt.div_ceil(W) * W;
        let col = || -> Result<Vec<f64>> {
            let mut v = try_vec(padded, "the shared regressor")?;
            v.resize(padded, 0.0);
            Ok(v)
        };
        let mut lin = Linear {
            y: [
                col()?,
                col()?,
                col()?,
                col()?,
                col()?,
                col()?,
                col()?,
                col()?,
            ],
            rate: [col()?, col()?],
        };
        let (l1, platform) = (batch.arm.l1[0], batch.platform.get(0));
        for (j, &tj) in t.iter().enumerate() {
            let s = State::from_columns(&x, j);
            let r = rows(l1, &platform.state_at(tj), &s, &Trig::new(s.phi1, s.phi2));
            for q in 0..BASE {
                lin.y[q][j] = r.m1[q];
                lin.y[BASE + q][j] = r.m2[q];
            }
            lin.rate[0][j] = s.dphi1;
            lin.rate[1][j] = s.dphi2 - s.dphi1;
        }
        Ok(Some(lin))
    }

    /// The nine reductions of designs `b0 .. b0 + m` (`m <= W`; the last, `nonfinite`, 0),
    /// each None when one of its reductions is not finite (the caller then takes the direct
    /// path for that design). The designs sit in the lanes and the samples are a loop, so
    /// each sample's regressor rows are read once for `W` designs; each lane's arithmetic is
    /// its own design's alone, so the result does not depend on which designs share a call.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // the sample index addresses every column at once
    pub(crate) fn reduce(
        &self,
        batch: &Batch<'_>,
        b0: usize,
        m: usize,
        weights: &[f64],
        span: f64,
    ) -> [Option<[f64; 9]>; W] {
        let pis: [[f64; BASE]; W] =
            std::array::from_fn(|i| base_params(&batch.arm.get(b0 + i.min(m - 1))));
        let pi: [Lanes<W>; BASE] =
            std::array::from_fn(|q| Lanes(std::array::from_fn(|i| pis[i][q])));
        let z = Lanes::<W>::splat(0.0);
        let (mut peak, mut sum) = ([z; 4], [z; 4]);
        let len = self.rate[0].len().min(weights.len());
        let [y0, y1, y2, y3, y4, y5, y6, y7] = &self.y;
        let (r0, r1) = (&self.rate[0][..len], &self.rate[1][..len]);
        let (y0, y1, y2, y3) = (&y0[..len], &y1[..len], &y2[..len], &y3[..len]);
        let (y4, y5, y6, y7) = (&y4[..len], &y5[..len], &y6[..len], &y7[..len]);
        let weights = &weights[..len];
        for j in 0..len {
            let sp = Lanes::<W>::splat;
            let m1 = pi[0] * sp(y0[j]) + pi[1] * sp(y1[j]) + pi[2] * sp(y2[j]) + pi[3] * sp(y3[j]);
            let m2 = pi[0] * sp(y4[j]) + pi[1] * sp(y5[j]) + pi[2] * sp(y6[j]) + pi[3] * sp(y7[j]);
            let w = sp(weights[j]);
            let p1 = m1 * sp(r0[j]);
            let p2 = m2 * sp(r1[j]);
            let v = [abs(m1), abs(m2), abs(p1), abs(p2)];
            for (pk, x) in peak.iter_mut().zip(v) {
                *pk = peak_of(*pk, x);
            }
            sum[0] = sum[0] + w * m1 * m1;
            sum[1] = sum[1] + w * m2 * m2;
            sum[2] = sum[2] + w * (v[2] + v[3]);
            sum[3] = sum[3] + w * (p1 + p2);
        }
        let rms = |s: f64| if span > 0.0 { (s / span).sqrt() } else { 0.0 };
        std::array::from_fn(|i| {
            let out = [
                peak[0].0[i],
                peak[1].0[i],
                rms(sum[0].0[i]),
                rms(sum[1].0[i]),
                peak[2].0[i],
                peak[3].0[i],
                sum[2].0[i],
                sum[3].0[i],
                0.0,
            ];
            (i < m && out.iter().all(|v| v.is_finite())).then_some(out)
        })
    }
}

#[cfg(test)]
mod tests {
    use crate::batch::reduce::reduce_inverse_paths_until;
    use crate::batch::{
        ArmColumns, Batch, CycloidalColumns, Frame, MotionBatch, MotionColumns, PlatformColumns,
    };
    use crate::error::NEVER;

    /// The fast path's reductions against the direct path's, over masses, payloads and
    /// inertias (every other parameter shared), on a rotating platform with a field.
    #[test]
    fn fast_path_is_the_direct_path() {
        let m1: Vec<f64> = (0..24).map(|i| 0.5 + 0.1 * i as f64).collect();
        let m2: Vec<f64> = (0..24).map(|i| 2.0 - 0.05 * i as f64).collect();
        let mp: Vec<f64> = (0..24).map(|i| 0.03 * (i % 5) as f64).collect();
        let j2: Vec<f64> = (0..24).map(|i| 0.01 + 0.002 * (i % 7) as f64).collect();
        let t: Vec<f64> = (0..157).map(|j| (j as f64 / 156.0).powf(1.2)).collect();
        let mut arm = ArmColumns::homogeneous(&[1.0], &[0.8], &m1, &m2);
        arm.payload = Some(&mp);
        arm.j2 = Some(&j2);
        let batch = Batch {
            arm,
            platform: PlatformColumns::uniform(&[1.2], &[0.5], &[0.3], &[-9.81]),
            motion: MotionBatch {
                n: m1.len(),
                motion: MotionColumns::Cycloidal(CycloidalColumns {
                    phi10: Some(&[0.2]),
                    ..CycloidalColumns::from_zero(&[1.0], &[2.0], &[std::f64::consts::TAU])
                }),
                t: &t,
            },
        };
        let n = m1.len();
        let run = |linear: bool| {
            let mut red: [Vec<f64>; 9] = std::array::from_fn(|_| vec![0.0; n]);
            let out = red.each_mut().map(|v| v.as_mut_slice());
            reduce_inverse_paths_until(&batch, Frame::Inertial, out, None, linear, &NEVER).unwrap();
            red
        };
        let (fast, direct) = (run(true), run(false));
        assert!(super::Linear::new(&batch, &NEVER).unwrap().is_some());
        for (f, d) in fast.iter().zip(&direct) {
            let scale = d.iter().fold(0.0f64, |a, v| a.max(v.abs())).max(1e-300);
            for (x, y) in f.iter().zip(d) {
                assert!((x - y).abs() <= 1e-12 * scale, "{x} vs {y}");
            }
        }
    }
}
