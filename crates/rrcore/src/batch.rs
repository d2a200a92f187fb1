//! Batches over designs and times, in structure-of-arrays form, run in parallel.
//!
//! A batch has `n` parameter sets (designs) and `T` shared time samples. Each parameter is a
//! contiguous slice of length `n`, or of length 1 for a value shared by the whole batch.
//! Outputs are flat arrays of `n * T` values, design-major (`out[b * T + j]`).
//!
//! The work is split into fixed chunks of the flat sample index and spread over rayon's pool;
//! every sample is computed by the same code whatever the split, so results do not depend on
//! the number of threads.

use crate::error::{checked_len, try_vec, Error, Result, Stop, NEVER};
use crate::gradient::gradient;
use crate::inverse::{inertial_with_gradient, platform_terms_with_gradient, Terms, Torques, Trig};
use crate::model::{default_centre, default_inertia, Arm, Coeffs, Platform};
use crate::motion::{Cycloidal, State};
use crate::real::{Lanes, Real};
use crate::simd;
use rayon::prelude::*;

/// Samples per parallel task: large enough to amortize scheduling, small enough to balance two
/// cores on a single long trajectory and to stay in cache.
pub const CHUNK: usize = 4096;

/// The value of a column at batch index `i` (a length-1 column is broadcast).
#[inline(always)]
pub(crate) fn at(col: &[f64], i: usize) -> f64 {
    if col.len() == 1 {
        col[0]
    } else {
        col[i]
    }
}

fn check_len(name: &str, col: &[f64], n: usize) -> Result<()> {
    if col.len() == 1 || col.len() == n {
        Ok(())
    } else {
        Err(Error::Shape {
            name: name.to_string(),
            got: col.len(),
            expected: if n == 1 {
                "1".into()
            } else {
                format!("1 or {n}")
            },
        })
    }
}

/// The designs a validation must visit: `n` when some column has a value per design, else one
/// (a batch of shared values is checked once, however large `n` is).
fn distinct(cols: &[Option<&[f64]>], n: usize) -> usize {
    if cols.iter().flatten().any(|c| c.len() > 1) {
        n
    } else {
        n.min(1)
    }
}

/// The one check of output times for every entry point: at least `min_len` samples, all
/// finite, strictly increasing. The error names the index of the first offender.
pub fn check_times(name: &str, t: &[f64], min_len: usize) -> Result<()> {
    if t.len() < min_len.max(1) {
        return Err(Error::Shape {
            name: name.into(),
            got: t.len(),
            expected: format!("at least {} time samples", min_len.max(1)),
        });
    }
    // Fast path, vectorized (it reads every time of every call).
    if simd::dispatch(Increasing(t)) && first_nonfinite(t).is_none() {
        return Ok(());
    }
    if let Some(j) = t.iter().position(|v| !v.is_finite()) {
        return Err(Error::Parameter {
            name: name.into(),
            value: t[j],
            index: Some(j),
            reason: "times must be finite",
        });
    }
    if let Some(j) = t.windows(2).position(|w| w[1] <= w[0]) {
        return Err(Error::Parameter {
            name: name.into(),
            value: t[j + 1],
            index: Some(j + 1),
            reason: "times must be strictly increasing",
        });
    }
    Ok(())
}

/// Adds the batch index to a parameter error (only for batched columns).
fn indexed(e: Error, i: usize, n: usize) -> Error {
    match e {
        Error::Parameter {
            name,
            value,
            reason,
            ..
        } => Error::Parameter {
            name,
            value,
            index: (n > 1).then_some(i),
            reason,
        },
        other => other,
    }
}

/// The arm's parameters over a batch. `None` for `c` or `J` means a homogeneous bar.
#[derive(Debug, Clone, Copy)]
pub struct ArmColumns<'a> {
    /// Length of OA.
    pub l1: &'a [f64],
    /// Length of AB.
    pub l2: &'a [f64],
    /// Mass of OA.
    pub m1: &'a [f64],
    /// Mass of AB.
    pub m2: &'a [f64],
    /// Centre of OA (default `l1/2`).
    pub c1: Option<&'a [f64]>,
    /// Centre of AB (default `l2/2`).
    pub c2: Option<&'a [f64]>,
    /// Central inertia of OA (default `m1 l1^2/12`).
    pub j1: Option<&'a [f64]>,
    /// Central inertia of AB (default `m2 l2^2/12`).
    pub j2: Option<&'a [f64]>,
    /// Point mass at B (default 0).
    pub payload: Option<&'a [f64]>,
}

impl<'a> ArmColumns<'a> {
    /// Homogeneous bars (centres at mid-length, `J = m l^2 / 12`) and no payload.
    pub fn homogeneous(l1: &'a [f64], l2: &'a [f64], m1: &'a [f64], m2: &'a [f64]) -> Self {
        ArmColumns {
            l1,
            l2,
            m1,
            m2,
            c1: None,
            c2: None,
            j1: None,
            j2: None,
            payload: None,
        }
    }
}

impl ArmColumns<'_> {
    /// The arm of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Arm {
        let (l1, l2, m1, m2) = (
            at(self.l1, i),
            at(self.l2, i),
            at(self.m1, i),
            at(self.m2, i),
        );
        Arm {
            l1,
            l2,
            m1,
            m2,
            c1: self.c1.map_or_else(|| default_centre(l1), |c| at(c, i)),
            c2: self.c2.map_or_else(|| default_centre(l2), |c| at(c, i)),
            j1: self
                .j1
                .map_or_else(|| default_inertia(m1, l1), |c| at(c, i)),
            j2: self
                .j2
                .map_or_else(|| default_inertia(m2, l2), |c| at(c, i)),
            payload: self.payload.map_or(0.0, |c| at(c, i)),
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 9] {
        [
            ("l1", Some(self.l1)),
            ("l2", Some(self.l2)),
            ("m1", Some(self.m1)),
            ("m2", Some(self.m2)),
            ("c1", self.c1),
            ("c2", self.c2),
            ("J1", self.j1),
            ("J2", self.j2),
            ("payload", self.payload),
        ]
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        let cols = self.columns();
        for (name, col) in cols {
            if let Some(col) = col {
                check_len(name, col, n)?;
            }
        }
        let m = distinct(&cols.map(|(_, c)| c), n);
        (0..m).try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

/// The platform's parameters over a batch.
#[derive(Debug, Clone, Copy)]
pub struct PlatformColumns<'a> {
    /// Rate at t = 0.
    pub omega: &'a [f64],
    /// Constant angular acceleration.
    pub omega_dot: &'a [f64],
    /// Hinge distance from the axis.
    pub radius: &'a [f64],
    /// Field, platform x.
    pub gx: &'a [f64],
    /// Field, platform y.
    pub gy: &'a [f64],
    /// Spin-up duration (default 0: constant rate).
    pub spin_duration: Option<&'a [f64]>,
    /// Gravitational parameter of a central field's body (default 0: uniform field).
    pub gradient_mu: Option<&'a [f64]>,
}

impl<'a> PlatformColumns<'a> {
    /// A constant rate (no spin-up, no angular acceleration) and a uniform field.
    pub fn uniform(omega: &'a [f64], radius: &'a [f64], gx: &'a [f64], gy: &'a [f64]) -> Self {
        PlatformColumns {
            omega,
            omega_dot: &[0.0],
            radius,
            gx,
            gy,
            spin_duration: None,
            gradient_mu: None,
        }
    }
}

impl PlatformColumns<'_> {
    /// The platform of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Platform {
        Platform {
            omega: at(self.omega, i),
            omega_dot: at(self.omega_dot, i),
            radius: at(self.radius, i),
            gx: at(self.gx, i),
            gy: at(self.gy, i),
            spin_duration: self.spin_duration.map_or(0.0, |c| at(c, i)),
            gradient_mu: self.gradient_mu.map_or(0.0, |c| at(c, i)),
        }
    }

    /// Whether any design has a gravity gradient.
    pub fn has_gradient(&self) -> bool {
        self.gradient_mu
            .is_some_and(|c| c.iter().any(|&v| v != 0.0))
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        let cols = [
            ("omega", self.omega),
            ("omega_dot", self.omega_dot),
            ("radius", self.radius),
            ("gravity_x", self.gx),
            ("gravity_y", self.gy),
        ];
        for (name, col) in cols {
            check_len(name, col, n)?;
        }
        for (name, col) in [
            ("spin_duration", self.spin_duration),
            ("gradient_mu", self.gradient_mu),
        ] {
            if let Some(col) = col {
                check_len(name, col, n)?;
            }
        }
        let all = [
            Some(self.omega),
            Some(self.omega_dot),
            Some(self.radius),
            Some(self.gx),
            Some(self.gy),
            self.spin_duration,
            self.gradient_mu,
        ];
        let m = distinct(&all, n);
        (0..m).try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

/// The cycloidal law's parameters over a batch.
#[derive(Debug, Clone, Copy)]
pub struct CycloidalColumns<'a> {
    /// Amplitude of OA.
    pub a1: &'a [f64],
    /// Amplitude of AB.
    pub a2: &'a [f64],
    /// Angular frequency.
    pub w0: &'a [f64],
}

impl CycloidalColumns<'_> {
    /// The law of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Cycloidal {
        Cycloidal {
            a1: at(self.a1, i),
            a2: at(self.a2, i),
            w0: at(self.w0, i),
        }
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        for (name, col) in [("A1", self.a1), ("A2", self.a2), ("omega0", self.w0)] {
            check_len(name, col, n)?;
        }
        let m = distinct(&[Some(self.a1), Some(self.a2), Some(self.w0)], n);
        (0..m).try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}

/// Explicit joint states: each slice has `T` values (shared by all designs) or `n * T`.
#[derive(Debug, Clone, Copy)]
pub struct StateColumns<'a> {
    /// Angle of OA.
    pub phi1: &'a [f64],
    /// Angle of AB.
    pub phi2: &'a [f64],
    /// Rate of OA.
    pub dphi1: &'a [f64],
    /// Rate of AB.
    pub dphi2: &'a [f64],
    /// Acceleration of OA.
    pub ddphi1: &'a [f64],
    /// Acceleration of AB.
    pub ddphi2: &'a [f64],
}

impl StateColumns<'_> {
    fn columns(&self) -> [(&'static str, &[f64]); 6] {
        [
            ("phi1", self.phi1),
            ("phi2", self.phi2),
            ("dphi1", self.dphi1),
            ("dphi2", self.dphi2),
            ("ddphi1", self.ddphi1),
            ("ddphi2", self.ddphi2),
        ]
    }

    fn validate(&self, n: usize, nt: usize) -> Result<()> {
        let all = checked_len(n, nt, "the joint states")?;
        for (name, col) in self.columns() {
            if col.len() != nt && col.len() != all {
                return Err(Error::Shape {
                    name: name.to_string(),
                    got: col.len(),
                    expected: format!("{nt} (the times) or {all} (designs x times)"),
                });
            }
            if let Some(i) = col.iter().position(|v| !v.is_finite()) {
                return Err(Error::Parameter {
                    name: name.to_string(),
                    value: col[i],
                    index: Some(i),
                    reason: "must be finite",
                });
            }
        }
        Ok(())
    }
}

/// How the joints move: a law per design, or explicit states.
#[derive(Debug, Clone, Copy)]
pub enum MotionColumns<'a> {
    /// The cycloidal law (1)-(2).
    Cycloidal(CycloidalColumns<'a>),
    /// Sampled angles, rates and accelerations.
    States(StateColumns<'a>),
}

/// How `n` designs move at the shared times `t`.
#[derive(Debug, Clone, Copy)]
pub struct MotionBatch<'a> {
    /// Number of designs.
    pub n: usize,
    /// The joints' motion.
    pub motion: MotionColumns<'a>,
    /// Time samples shared by all designs (s).
    pub t: &'a [f64],
}

impl MotionBatch<'_> {
    /// Checks the design count, the times and the motion.
    pub fn validate(&self) -> Result<()> {
        if self.n == 0 {
            return Err(Error::Shape {
                name: "batch".into(),
                got: 0,
                expected: "at least one design".into(),
            });
        }
        check_times("t", self.t, 1)?;
        checked_len(self.n, self.t.len(), "the designs' time series")?;
        match &self.motion {
            MotionColumns::Cycloidal(law) => law.validate(self.n),
            MotionColumns::States(states) => states.validate(self.n, self.t.len()),
        }
    }

    /// Number of samples, `n * T` (saturating; [`MotionBatch::validate`] refuses a batch
    /// whose count overflows).
    pub fn samples(&self) -> usize {
        self.n.saturating_mul(self.t.len())
    }

    /// The design's motion parameters (the law's; explicit states have none per design).
    pub(crate) fn params(&self, b: usize) -> Vec<(&'static str, f64)> {
        match &self.motion {
            MotionColumns::Cycloidal(law) => {
                let l = law.get(b);
                vec![("A1", l.a1), ("A2", l.a2), ("omega0", l.w0)]
            }
            MotionColumns::States(_) => Vec::new(),
        }
    }

    /// The explicit states of design `b` at sample `j` (none for a law).
    pub(crate) fn state_params(&self, b: usize, j: usize) -> Vec<(&'static str, f64)> {
        let nt = self.t.len();
        match &self.motion {
            MotionColumns::Cycloidal(_) => Vec::new(),
            MotionColumns::States(s) => s
                .columns()
                .iter()
                .map(|(k, c)| (*k, if c.len() == nt { c[j] } else { c[b * nt + j] }))
                .collect(),
        }
    }

    /// Splits the flat samples `start .. start + len` by design: yields `(b, j0, j1, k0)` for
    /// design `b`'s times `j0..j1`, whose outputs start at `k0` within the range. (An iterator,
    /// not a callback: the loop body must stay inside the dispatched kernel, see `simd`.)
    #[inline(always)]
    fn segments(
        &self,
        start: usize,
        len: usize,
    ) -> impl Iterator<Item = (usize, usize, usize, usize)> {
        let nt = self.t.len();
        let end = start + len;
        let mut idx = start;
        std::iter::from_fn(move || {
            if idx >= end {
                return None;
            }
            let b = idx / nt;
            let seg_end = end.min((b + 1) * nt);
            let seg = (b, idx - b * nt, seg_end - b * nt, idx - start);
            idx = seg_end;
            Some(seg)
        })
    }

    /// The states of design `b` at `W` times `t[j0 + l]` (lanes past `j1` repeat the last
    /// time, so every sample is computed by the same code wherever it falls).
    #[inline(always)]
    fn lanes<const W: usize>(
        &self,
        b: usize,
        j0: usize,
        j1: usize,
        clock: Option<(Lanes<W>, Lanes<W>)>,
    ) -> (Lanes<W>, State<Lanes<W>>) {
        let nt = self.t.len();
        let t = load_lanes(self.t, 0, j0, j1);
        let x = match &self.motion {
            MotionColumns::Cycloidal(law) => match clock {
                Some(sc) => law.get(b).state_from(t, sc),
                None => law.get(b).state(t),
            },
            MotionColumns::States(s) => {
                let base = |c: &[f64]| if c.len() == nt { 0 } else { b * nt };
                let pick = |c: &[f64]| load_lanes(c, base(c), j0, j1);
                State {
                    phi1: pick(s.phi1),
                    phi2: pick(s.phi2),
                    dphi1: pick(s.dphi1),
                    dphi2: pick(s.dphi2),
                    ddphi1: pick(s.ddphi1),
                    ddphi2: pick(s.ddphi2),
                }
            }
        };
        (t, x)
    }
}

/// Lanes `c[base + j0 .. base + j0 + W]`, the tail (past `j1`) repeating `c[base + j1 - 1]`.
/// A plain function with plain loops, no closures: a call left in a vector kernel makes the
/// compiler keep every lane in memory around it (all vector registers are caller-saved), which
/// cost the inverse dynamics 30%.
#[inline(always)]
fn load_lanes<const W: usize>(c: &[f64], base: usize, j0: usize, j1: usize) -> Lanes<W> {
    let mut a = [0.0; W];
    if j0 + W <= j1 {
        a.copy_from_slice(&c[base + j0..base + j0 + W]);
    } else {
        for (l, v) in a.iter_mut().enumerate() {
            *v = c[base + (j0 + l).min(j1 - 1)];
        }
    }
    Lanes(a)
}

/// Stores the first `m` lanes of `v` at `buf[k..]` (plain loops, no memcpy call: see
/// [`load_lanes`]).
#[inline(always)]
fn store_lanes<const W: usize>(buf: &mut [f64], k: usize, m: usize, v: &Lanes<W>) {
    if m == W {
        buf[k..k + W].copy_from_slice(&v.0);
    } else {
        for (b, x) in buf[k..k + m].iter_mut().zip(v.0) {
            *b = x;
        }
    }
}

/// What every design of a batch shares of its motion, computed once per call: a sweep over
/// arms and platforms then pays only the dynamics' arithmetic per design, and a sweep over
/// amplitudes skips the law's own `sin_cos`. Computed by the same lane code as the per-design
/// path, so the results are the same bits either way.
pub(crate) struct SharedMotion {
    /// Full: t, phi1, phi2, dphi1, dphi2, ddphi1, ddphi2, s1, c1, s2, c2, s, c.
    /// Clock only (one `w0`, amplitudes per design): t, sin(w0 t), cos(w0 t).
    /// Each column padded to whole lane blocks by repeating the last time.
    cols: Vec<Vec<f64>>,
}

/// Largest time count for which [`SharedMotion`] is built (its columns must stay small).
const SHARED_MAX_TIMES: usize = 1 << 16;

struct SharedKernel<'a> {
    motion: &'a MotionBatch<'a>,
    cols: &'a mut [Vec<f64>],
}

impl simd::Kernel for SharedKernel<'_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let nt = self.motion.t.len();
        let full = self.cols.len() == 13;
        for jb in (0..nt).step_by(W) {
            let (t, x) = self.motion.lanes::<W>(0, jb, nt, None);
            let z = Lanes::splat(0.0);
            let vals: [Lanes<W>; 13] = if full {
                let tr = Trig::new(x.phi1, x.phi2);
                [
                    t, x.phi1, x.phi2, x.dphi1, x.dphi2, x.ddphi1, x.ddphi2, tr.s1, tr.c1, tr.s2,
                    tr.c2, tr.s, tr.c,
                ]
            } else {
                let MotionColumns::Cycloidal(law) = &self.motion.motion else {
                    return;
                };
                let (s, c) = (Lanes::splat(law.w0[0]) * t).sin_cos();
                [t, s, c, z, z, z, z, z, z, z, z, z, z]
            };
            for (col, v) in self.cols.iter_mut().zip(vals) {
                col[jb..jb + W].copy_from_slice(&v.0);
            }
        }
        // The extra block repeats the last sample (its lanes are never stored).
        let end = nt.div_ceil(W) * W;
        for col in self.cols.iter_mut() {
            let last = col[nt - 1];
            col[end..].fill(last);
        }
    }
}

impl MotionBatch<'_> {
    /// The shared part of the motion, when there is one worth caching.
    pub(crate) fn shared(&self) -> Option<SharedMotion> {
        let nt = self.t.len();
        let ncols = match &self.motion {
            MotionColumns::Cycloidal(l) if l.w0.len() == 1 => {
                if l.a1.len() == 1 && l.a2.len() == 1 {
                    13
                } else {
                    3
                }
            }
            MotionColumns::States(s) if s.columns().iter().all(|(_, c)| c.len() == nt) => 13,
            _ => return None,
        };
        if self.n < 2 || nt > SHARED_MAX_TIMES {
            return None;
        }
        // One extra block, so a block starting at any time (segments start anywhere) fits.
        let padded = nt.div_ceil(W) * W + W;
        let mut cols: Vec<Vec<f64>> = (0..ncols).map(|_| vec![0.0; padded]).collect();
        simd::dispatch(SharedKernel {
            motion: self,
            cols: &mut cols,
        });
        Some(SharedMotion { cols })
    }
}

impl SharedMotion {
    #[inline(always)]
    fn col(&self, i: usize, jb: usize) -> Lanes<W> {
        let mut a = [0.0; W];
        a.copy_from_slice(&self.cols[i][jb..jb + W]);
        Lanes(a)
    }

    /// Whether the whole motion is cached (else only the law's clock).
    fn is_full(&self) -> bool {
        self.cols.len() == 13
    }
}

/// Where a block's times, joint states and their trigonometry come from. Chosen once per
/// design segment, so that each dispatched kernel has a single source: a kernel holding all
/// three (a branch per block) ran the common case 30% slower.
pub(crate) trait StateSource: Copy {
    /// The block of design `b` starting at time `jb` (lanes past `j1` repeat a sample).
    fn states(
        &self,
        motion: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>);
}

/// The law (or explicit states) evaluated per design.
#[derive(Clone, Copy)]
pub(crate) struct Computed;

/// The whole motion from the cache (every design moves the same way).
#[derive(Clone, Copy)]
pub(crate) struct FullCache<'a>(&'a SharedMotion);

/// The law's clock `sin, cos (w0 t)` from the cache, the rest per design.
#[derive(Clone, Copy)]
pub(crate) struct ClockCache<'a>(&'a SharedMotion);

impl StateSource for Computed {
    #[inline(always)]
    fn states(
        &self,
        m: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let (t, x) = m.lanes::<W>(b, jb, j1, None);
        (t, x, Trig::new(x.phi1, x.phi2))
    }
}

impl StateSource for FullCache<'_> {
    #[inline(always)]
    fn states(
        &self,
        _: &MotionBatch<'_>,
        _: usize,
        jb: usize,
        _: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let c = |i| self.0.col(i, jb);
        let x = State {
            phi1: c(1),
            phi2: c(2),
            dphi1: c(3),
            dphi2: c(4),
            ddphi1: c(5),
            ddphi2: c(6),
        };
        let tr = Trig {
            s1: c(7),
            c1: c(8),
            s2: c(9),
            c2: c(10),
            s: c(11),
            c: c(12),
        };
        (c(0), x, tr)
    }
}

impl StateSource for ClockCache<'_> {
    #[inline(always)]
    fn states(
        &self,
        m: &MotionBatch<'_>,
        b: usize,
        jb: usize,
        j1: usize,
    ) -> (Lanes<W>, State<Lanes<W>>, Trig<Lanes<W>>) {
        let clock = (self.0.col(1, jb), self.0.col(2, jb));
        let (t, x) = m.lanes::<W>(b, jb, j1, Some(clock));
        (t, x, Trig::new(x.phi1, x.phi2))
    }
}

/// Work to run on one design with a state source and a spin-up flag fixed at compile time.
pub(crate) trait DesignWork {
    /// What it returns.
    type Output;
    /// Does it.
    fn run<S: StateSource, const SPIN: bool>(self, src: S) -> Self::Output;
}

/// Runs `work` dispatched (see `simd`) with the source and spin-up variant of `design`.
#[inline(always)]
pub(crate) fn with_variant<K: DesignWork>(
    shared: Option<&SharedMotion>,
    spins: bool,
    work: K,
) -> K::Output {
    struct Run<K, S, const SPIN: bool>(K, S);
    impl<K: DesignWork, S: StateSource, const SPIN: bool> simd::Kernel for Run<K, S, SPIN> {
        type Output = K::Output;
        #[inline(always)]
        fn run(self) -> K::Output {
            self.0.run::<S, SPIN>(self.1)
        }
    }
    match (shared, spins) {
        (None, false) => simd::dispatch(Run::<K, Computed, false>(work, Computed)),
        (None, true) => simd::dispatch(Run::<K, Computed, true>(work, Computed)),
        (Some(sh), false) if sh.is_full() => {
            simd::dispatch(Run::<K, FullCache, false>(work, FullCache(sh)))
        }
        (Some(sh), true) if sh.is_full() => {
            simd::dispatch(Run::<K, FullCache, true>(work, FullCache(sh)))
        }
        (Some(sh), false) => simd::dispatch(Run::<K, ClockCache, false>(work, ClockCache(sh))),
        (Some(sh), true) => simd::dispatch(Run::<K, ClockCache, true>(work, ClockCache(sh))),
    }
}

/// A batch of designs (arm and platform) with their motion.
#[derive(Debug, Clone, Copy)]
pub struct Batch<'a> {
    /// The arms.
    pub arm: ArmColumns<'a>,
    /// The platforms.
    pub platform: PlatformColumns<'a>,
    /// The designs' count, motion and times.
    pub motion: MotionBatch<'a>,
}

impl Batch<'_> {
    /// Checks every input; after this the kernels cannot fail.
    pub fn validate(&self) -> Result<()> {
        self.motion.validate()?;
        self.arm.validate(self.motion.n)?;
        self.platform.validate(self.motion.n)?;
        check_reach(&self.arm, &self.platform, self.motion.n)
    }
}

/// With a central field, the arm must not reach the body's centre: `l1 + l2 < radius` for
/// every design. (The field is singular there; the quadrature would return finite but
/// meaningless torques, or none.) Call after both columns are validated.
pub(crate) fn check_reach(arm: &ArmColumns<'_>, p: &PlatformColumns<'_>, n: usize) -> Result<()> {
    if !p.has_gradient() {
        return Ok(());
    }
    let cols = [Some(arm.l1), Some(arm.l2), Some(p.radius), p.gradient_mu];
    (0..distinct(&cols, n)).try_for_each(|i| {
        let (a, pl) = (arm.get(i), p.get(i));
        if pl.gradient_mu > 0.0 && a.l1 + a.l2 >= pl.radius {
            Err(indexed(
                Error::parameter(
                    "radius",
                    pl.radius,
                    "must exceed the arm's reach l1 + l2 with a central field \
                     (gradient_mu > 0): the arm would reach the body's centre",
                ),
                i,
                n,
            ))
        } else {
            Ok(())
        }
    })
}

/// Which formulation computes the torques.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Frame {
    /// Inertial-frame closed form ([`inertial`]).
    Inertial,
    /// Platform frame with generalized inertial forces ([`platform_terms`]).
    Platform,
}

/// Names of the platform-frame contributions, in the order of [`InverseOut::terms`].
pub const TERM_NAMES: [&str; 7] = [
    "relative",
    "transport",
    "coriolis",
    "euler",
    "origin",
    "gravity",
    "gradient",
];

fn term_list<R: Real>(t: &Terms<R>) -> [Torques<R>; 7] {
    [
        t.relative,
        t.transport,
        t.coriolis,
        t.euler,
        t.origin,
        t.gravity,
        t.gradient,
    ]
}

/// Output buffers of [`inverse_dynamics`], each of `n * T` values.
#[derive(Debug)]
pub struct InverseOut<'a> {
    /// Motor torque at O.
    pub m1: &'a mut [f64],
    /// Motor torque at A.
    pub m2: &'a mut [f64],
    /// Platform frame only: 14 buffers, the M1 and M2 contributions of each of
    /// [`TERM_NAMES`] in turn (`[relative.m1, relative.m2, transport.m1, ...]`).
    pub terms: Option<Vec<&'a mut [f64]>>,
}

/// Where the first non-finite output value is: flat sample index, output buffer, value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NonFiniteAt {
    pub index: usize,
    pub buf: usize,
    pub value: f64,
}

/// The first value of `buf` that is not finite. Fast path without branches (`x * 0` is 0 for a
/// finite `x` and NaN otherwise; eight sums let the compiler vectorize), so checking every
/// output while it is still in cache costs about a percent of computing it.
#[inline]
pub(crate) fn first_nonfinite(buf: &[f64]) -> Option<usize> {
    if simd::dispatch(AllFinite(buf)) {
        None
    } else {
        buf.iter().position(|v| !v.is_finite())
    }
}

/// Whether every value is finite, compiled for the widest vectors (see `simd`).
struct AllFinite<'a>(&'a [f64]);

impl simd::Kernel for AllFinite<'_> {
    type Output = bool;
    #[inline(always)]
    fn run(self) -> bool {
        let mut acc = [0.0f64; 16];
        let mut blocks = self.0.chunks_exact(16);
        for c in &mut blocks {
            for (a, v) in acc.iter_mut().zip(c) {
                *a += v * 0.0;
            }
        }
        let tail: f64 = blocks.remainder().iter().map(|v| v * 0.0).sum();
        acc.iter().sum::<f64>() + tail == 0.0
    }
}

/// Whether the times increase strictly (a NaN fails `>`), compiled for the widest vectors.
struct Increasing<'a>(&'a [f64]);

impl simd::Kernel for Increasing<'_> {
    type Output = bool;
    #[inline(always)]
    fn run(self) -> bool {
        let t = self.0;
        if t.len() < 2 {
            return true;
        }
        // Branch-free over blocks: count the steps that increase (a NaN fails `>`).
        let (a, b) = (&t[..t.len() - 1], &t[1..]);
        let mut good = [0u64; 8];
        let mut ca = a.chunks_exact(8);
        let mut cb = b.chunks_exact(8);
        for (x, y) in (&mut ca).zip(&mut cb) {
            for l in 0..8 {
                good[l] += u64::from(y[l] > x[l]);
            }
        }
        let tail = ca
            .remainder()
            .iter()
            .zip(cb.remainder())
            .filter(|(x, y)| y > x)
            .count();
        good.iter().sum::<u64>() + tail as u64 == a.len() as u64
    }
}

/// Splits every buffer into consecutive chunks of [`CHUNK`] values and runs `f(start, chunk)`
/// on the chunks in parallel (see [`for_each_chunk_of`]).
pub(crate) fn for_each_chunk<F>(
    bufs: Vec<&mut [f64]>,
    scan: usize,
    stop: &Stop,
    f: F,
) -> Result<Option<NonFiniteAt>>
where
    F: Fn(usize, &mut [&mut [f64]]) + Sync + Send,
{
    for_each_chunk_of(CHUNK, bufs, scan, stop, f)
}

/// [`for_each_chunk`] with chunks of `chunk` values. Each chunk first polls `stop` (a raised
/// flag skips the remaining chunks and returns [`Error::Cancelled`]), and after `f` scans its
/// first `scan` buffers for non-finite values; the lowest such sample is returned.
pub(crate) fn for_each_chunk_of<F>(
    chunk: usize,
    bufs: Vec<&mut [f64]>,
    scan: usize,
    stop: &Stop,
    f: F,
) -> Result<Option<NonFiniteAt>>
where
    F: Fn(usize, &mut [&mut [f64]]) + Sync + Send,
{
    let len = bufs.first().map_or(0, |b| b.len());
    let count = len.div_ceil(chunk);
    let mut chunks: Vec<Vec<&mut [f64]>> = try_vec(count, "the chunk table")?;
    for _ in 0..count {
        chunks.push(try_vec(bufs.len(), "the chunk table")?);
    }
    for buf in bufs {
        for (k, c) in buf.chunks_mut(chunk).enumerate() {
            chunks[k].push(c);
        }
    }
    let first = std::sync::Mutex::new(None::<NonFiniteAt>);
    chunks.into_par_iter().enumerate().for_each(|(k, mut c)| {
        if stop.raised() {
            return;
        }
        f(k * chunk, &mut c);
        for (i, buf) in c.iter().take(scan).enumerate() {
            if let Some(j) = first_nonfinite(buf) {
                let at = NonFiniteAt {
                    index: k * chunk + j,
                    buf: i,
                    value: buf[j],
                };
                // Rare (an error follows), so a lock is fine; keep the lowest sample.
                let mut g = first.lock().unwrap_or_else(|e| e.into_inner());
                if g.is_none_or(|g| (at.index, at.buf) < (g.index, g.buf)) {
                    *g = Some(at);
                }
            }
        }
    });
    stop.check()?;
    Ok(first.into_inner().unwrap_or_else(|e| e.into_inner()))
}

/// Words on which inputs of a design are extreme, for an error on a non-finite result:
/// magnitudes of at least 1e15 or (non-zero) at most 1e-15, and an arm long enough to reach
/// the centre of a central field. Lists the largest inputs when none is extreme.
pub(crate) fn extreme_hint(
    params: &[(&str, f64)],
    arm: Option<&Arm>,
    p: Option<&Platform>,
) -> String {
    let mut notes: Vec<String> = params
        .iter()
        .filter(|(_, v)| v.abs() >= 1e15 || (*v != 0.0 && v.abs() <= 1e-15))
        .map(|(k, v)| format!("{k} = {v:e}"))
        .collect();
    if let (Some(a), Some(p)) = (arm, p) {
        let reach = a.l1 + a.l2;
        if p.gradient_mu > 0.0 && reach >= p.radius {
            notes.push(format!(
                "the arm (l1 + l2 = {reach:e}) can reach the centre of the central field \
                 (radius = {:e})",
                p.radius
            ));
        }
    }
    if !notes.is_empty() {
        return format!(
            "extreme inputs of this design (the arithmetic overflows): {}",
            notes.join(", ")
        );
    }
    let mut big: Vec<&(&str, f64)> = params.iter().collect();
    big.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let top: Vec<String> = big
        .iter()
        .take(3)
        .map(|(k, v)| format!("{k} = {v:e}"))
        .collect();
    format!(
        "no input of this design is extreme; its largest are {}",
        top.join(", ")
    )
}

/// An arm's and a platform's parameters by their public names.
pub(crate) fn design_params(a: &Arm, p: &Platform) -> Vec<(&'static str, f64)> {
    vec![
        ("l1", a.l1),
        ("l2", a.l2),
        ("m1", a.m1),
        ("m2", a.m2),
        ("c1", a.c1),
        ("c2", a.c2),
        ("J1", a.j1),
        ("J2", a.j2),
        ("payload", a.payload),
        ("omega", p.omega),
        ("omega_dot", p.omega_dot),
        ("radius", p.radius),
        ("gravity_x", p.gx),
        ("gravity_y", p.gy),
        ("spin_duration", p.spin_duration),
        ("gradient_mu", p.gradient_mu),
    ]
}

impl Batch<'_> {
    /// [`Error::NonFinite`] for output `output` found at flat sample `at`.
    pub(crate) fn nonfinite(&self, output: &'static str, at: NonFiniteAt) -> Error {
        let nt = self.motion.t.len();
        let (b, j) = (at.index / nt, at.index % nt);
        let (arm, p) = (self.arm.get(b), self.platform.get(b));
        let mut params = design_params(&arm, &p);
        params.extend(self.motion.params(b));
        params.extend(self.motion.state_params(b, j));
        Error::NonFinite {
            output,
            value: at.value,
            design: b,
            sample: j,
            t: self.motion.t[j],
            hint: extreme_hint(&params, Some(&arm), Some(&p)),
        }
    }
}

fn check_out(name: &str, buf: &[f64], len: usize) -> Result<()> {
    if buf.len() == len {
        Ok(())
    } else {
        Err(Error::Shape {
            name: name.to_string(),
            got: buf.len(),
            expected: len.to_string(),
        })
    }
}

/// Lanes per block (time samples of one design): two AVX-512 registers (four AVX2): two independent dependency chains per
/// operation keep the FMA units busy (measured: 16 beats 8 and 32).
pub(crate) const W: usize = 16;

/// One design segment's torques (M1, M2, then the terms if asked), [`W`] time samples at a
/// time.
struct InverseSegment<'a, 'b, 'c, 'd> {
    batch: &'a Batch<'a>,
    frame: Frame,
    with_terms: bool,
    design: &'d Design,
    range: (usize, usize, usize),
    bufs: &'b mut [&'c mut [f64]],
}

impl DesignWork for InverseSegment<'_, '_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn run<S: StateSource, const SPIN: bool>(self, src: S) {
        let InverseSegment {
            batch,
            frame,
            with_terms,
            design,
            range: (j0, j1, k0),
            bufs,
        } = self;
        for jb in (j0..j1).step_by(W) {
            let blk = design.block::<S, SPIN>(batch, frame, src, jb, j1);
            let k = k0 + (jb - j0);
            let m = W.min(j1 - jb);
            let store = |buf: &mut [f64], v: &Lanes<W>| store_lanes(buf, k, m, v);
            if let (true, Some(terms)) = (with_terms, &blk.terms) {
                for (i, term) in term_list(terms).iter().enumerate() {
                    store(bufs[2 + 2 * i], &term.m1);
                    store(bufs[3 + 2 * i], &term.m2);
                }
            }
            store(bufs[0], &blk.total.m1);
            store(bufs[1], &blk.total.m2);
        }
    }
}

/// Torques of the flat samples `start ..` into `bufs`, design segment by design segment, each
/// run as its own dispatched kernel variant.
fn inverse_chunk(
    batch: &Batch<'_>,
    frame: Frame,
    shared: Option<&SharedMotion>,
    with_terms: bool,
    start: usize,
    bufs: &mut [&mut [f64]],
) {
    let len = bufs[0].len();
    for (b, j0, j1, k0) in batch.motion.segments(start, len) {
        let design = batch.design(b);
        let work = InverseSegment {
            batch,
            frame,
            with_terms,
            design: &design,
            range: (j0, j1, k0),
            bufs,
        };
        with_variant(shared, design.spins(), work);
    }
}

/// One design's constants, as lanes.
pub(crate) struct Design {
    b: usize,
    arm: Arm,
    coeffs: Coeffs<Lanes<W>>,
    platform: Platform,
}

/// The torques of one block of [`W`] time samples of one design.
pub(crate) struct Block {
    /// The joint states.
    pub x: State<Lanes<W>>,
    /// The motor torques.
    pub total: Torques<Lanes<W>>,
    /// Platform frame only: each term's contribution.
    pub terms: Option<Terms<Lanes<W>>>,
}

impl Batch<'_> {
    #[inline(always)]
    pub(crate) fn design(&self, b: usize) -> Design {
        let arm = self.arm.get(b);
        Design {
            b,
            arm,
            coeffs: arm.coeffs().splat(),
            platform: self.platform.get(b),
        }
    }
}

impl Design {
    /// Whether this design's platform spins up (the `SPIN` of [`Design::block`]).
    #[inline(always)]
    pub(crate) fn spins(&self) -> bool {
        self.platform.spin_duration > 0.0
    }

    /// Torques at the times `jb .. min(jb + W, j1)` (the tail repeats its last time).
    #[inline(always)]
    pub(crate) fn block<S: StateSource, const SPIN: bool>(
        &self,
        batch: &Batch<'_>,
        frame: Frame,
        src: S,
        jb: usize,
        j1: usize,
    ) -> Block {
        let (t, x, tr) = src.states(&batch.motion, self.b, jb, j1);
        let p = self.platform.state_with::<_, SPIN>(t);
        let grad = self.gradient(&x);
        let (total, terms) = match frame {
            Frame::Inertial => (
                inertial_with_gradient(&self.coeffs, &p, &x, &tr, grad),
                None,
            ),
            Frame::Platform => {
                let terms = platform_terms_with_gradient(&self.coeffs, &p, &x, &tr, grad);
                (terms.total(), Some(terms))
            }
        };
        Block { x, total, terms }
    }

    /// The gravity gradient's generalized forces at the block's angles (zero for a uniform
    /// field; the rare central-field case is computed lane by lane).
    #[inline(always)]
    fn gradient(&self, x: &State<Lanes<W>>) -> [Lanes<W>; 2] {
        if self.platform.gradient_mu == 0.0 {
            return [Lanes::splat(0.0), Lanes::splat(0.0)];
        }
        self.gradient_lanes(x)
    }

    /// The gradient lane by lane, kept out of line: it is rare, and inlined it would crowd the
    /// vector kernel's registers (measured: 26% slower inverse dynamics).
    #[cold]
    #[inline(never)]
    fn gradient_lanes(&self, x: &State<Lanes<W>>) -> [Lanes<W>; 2] {
        let p = &self.platform;
        let q: [[f64; 2]; W] = std::array::from_fn(|l| {
            gradient(&self.arm, p.radius, p.gradient_mu, x.phi1.0[l], x.phi2.0[l]).0
        });
        [Lanes::from_fn(|l| q[l][0]), Lanes::from_fn(|l| q[l][1])]
    }
}

/// Motor torques of every sample of the batch, by the chosen formulation.
///
/// With [`Frame::Platform`] and `out.terms` given, also each term's contributions.
pub fn inverse_dynamics(batch: &Batch<'_>, frame: Frame, out: InverseOut<'_>) -> Result<()> {
    inverse_dynamics_until(batch, frame, out, &NEVER)
}

/// [`inverse_dynamics`], stopping early with [`Error::Cancelled`] once `stop` is raised.
/// A non-finite torque is an [`Error::NonFinite`] naming the first design and sample.
pub fn inverse_dynamics_until(
    batch: &Batch<'_>,
    frame: Frame,
    out: InverseOut<'_>,
    stop: &Stop,
) -> Result<()> {
    batch.validate()?;
    let len = batch.motion.samples();
    check_out("M1", out.m1, len)?;
    check_out("M2", out.m2, len)?;
    let with_terms = out.terms.is_some();
    let mut bufs = vec![out.m1, out.m2];
    if let Some(terms) = out.terms {
        if terms.len() != 2 * TERM_NAMES.len() {
            return Err(Error::Shape {
                name: "terms".into(),
                got: terms.len(),
                expected: (2 * TERM_NAMES.len()).to_string(),
            });
        }
        for t in &terms {
            check_out("terms", t, len)?;
        }
        bufs.extend(terms);
    }
    let shared = batch.motion.shared();
    // M1 and M2 are scanned: a non-finite term makes its total non-finite too.
    let bad = for_each_chunk(bufs, 2, stop, |start, bufs| {
        inverse_chunk(batch, frame, shared.as_ref(), with_terms, start, bufs)
    })?;
    match bad {
        Some(at) => Err(batch.nonfinite(["M1", "M2"][at.buf], at)),
        None => Ok(()),
    }
}

/// States of the flat samples `start ..` into six buffers, by the same lane code as the
/// torques (so a law's states and the torques computed from it see the same angles).
struct StatesChunk<'a, 'b, 'c> {
    motion: &'a MotionBatch<'a>,
    start: usize,
    bufs: &'b mut [&'c mut [f64]],
}

impl simd::Kernel for StatesChunk<'_, '_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        let len = self.bufs[0].len();
        for (b, j0, j1, k0) in self.motion.segments(self.start, len) {
            for jb in (j0..j1).step_by(W) {
                let (_, x) = self.motion.lanes::<W>(b, jb, j1, None);
                let k = k0 + (jb - j0);
                let m = W.min(j1 - jb);
                let vals = [x.phi1, x.phi2, x.dphi1, x.dphi2, x.ddphi1, x.ddphi2];
                for (buf, v) in self.bufs.iter_mut().zip(vals) {
                    buf[k..k + m].copy_from_slice(&v.0[..m]);
                }
            }
        }
    }
}

/// The joint states of every sample (the law evaluated, or the explicit states broadcast),
/// into six buffers of `n * T`: phi1, phi2, dphi1, dphi2, ddphi1, ddphi2.
pub fn joint_states(motion: &MotionBatch<'_>, out: [&mut [f64]; 6]) -> Result<()> {
    joint_states_until(motion, out, &NEVER)
}

/// [`joint_states`], stopping early with [`Error::Cancelled`] once `stop` is raised. A
/// non-finite state (an extreme law) is an [`Error::NonFinite`].
pub fn joint_states_until(
    motion: &MotionBatch<'_>,
    out: [&mut [f64]; 6],
    stop: &Stop,
) -> Result<()> {
    motion.validate()?;
    let len = motion.samples();
    for buf in out.iter() {
        check_out("states", buf, len)?;
    }
    let bad = for_each_chunk(out.into(), 6, stop, |start, bufs| {
        simd::dispatch(StatesChunk {
            motion,
            start,
            bufs,
        })
    })?;
    let Some(at) = bad else { return Ok(()) };
    let nt = motion.t.len();
    let (b, j) = (at.index / nt, at.index % nt);
    let mut params = motion.params(b);
    params.extend(motion.state_params(b, j));
    Err(Error::NonFinite {
        output: STATE_NAMES[at.buf],
        value: at.value,
        design: b,
        sample: j,
        t: motion.t[j],
        hint: extreme_hint(&params, None, None),
    })
}

/// Names of [`joint_states`]' outputs, in order.
pub const STATE_NAMES: [&str; 6] = ["phi1", "phi2", "dphi1", "dphi2", "ddphi1", "ddphi2"];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::inverse::inertial;

    struct Owned {
        l1: Vec<f64>,
        m2: Vec<f64>,
        omega: Vec<f64>,
        a2: Vec<f64>,
        t: Vec<f64>,
    }

    fn owned(n: usize, nt: usize) -> Owned {
        Owned {
            l1: (0..n).map(|i| 0.5 + 0.01 * i as f64).collect(),
            m2: (0..n).map(|i| 1.0 + 0.003 * i as f64).collect(),
            omega: (0..n).map(|i| -2.0 + 0.004 * i as f64).collect(),
            a2: vec![2.0],
            t: (0..nt).map(|j| j as f64 / (nt - 1) as f64).collect(),
        }
    }

    fn batch(o: &Owned) -> Batch<'_> {
        Batch {
            arm: ArmColumns {
                c2: Some(&[0.3]),
                j2: Some(&[0.02]),
                ..ArmColumns::homogeneous(&o.l1, &[1.0], &[1.0], &o.m2)
            },
            platform: PlatformColumns {
                omega_dot: &[0.1],
                ..PlatformColumns::uniform(&o.omega, &[0.7], &[0.0], &[-9.81])
            },
            motion: MotionBatch {
                n: o.l1.len(),
                motion: MotionColumns::Cycloidal(CycloidalColumns {
                    a1: &[1.0],
                    a2: &o.a2,
                    w0: &[std::f64::consts::TAU],
                }),
                t: &o.t,
            },
        }
    }

    fn run(b: &Batch<'_>, frame: Frame) -> (Vec<f64>, Vec<f64>) {
        let len = b.motion.samples();
        let (mut m1, mut m2) = (vec![0.0; len], vec![0.0; len]);
        let out = InverseOut {
            m1: &mut m1,
            m2: &mut m2,
            terms: None,
        };
        inverse_dynamics(b, frame, out).unwrap();
        (m1, m2)
    }

    #[test]
    fn batch_equals_single_samples() {
        // 300 x 50 samples span several chunks, with chunk edges inside designs.
        let o = owned(300, 50);
        let b = batch(&o);
        for frame in [Frame::Inertial, Frame::Platform] {
            let (m1, m2) = run(&b, frame);
            for i in (0..300).step_by(37) {
                let k = b.arm.get(i).coeffs();
                let law = b.motion.motion;
                let MotionColumns::Cycloidal(law) = law else {
                    unreachable!()
                };
                for (j, &t) in o.t.iter().enumerate() {
                    let x = law.get(i).state(t);
                    let p = b.platform.get(i).state_at(t);
                    let q = inertial(&k, &p, &x, &Trig::new(x.phi1, x.phi2));
                    // The vector path (polynomial sin_cos, lanes) against the scalar path
                    // (libm): 1e-14 of the design's torque scale.
                    let row = &m1[i * o.t.len()..(i + 1) * o.t.len()];
                    let scale = row.iter().fold(1.0f64, |a, v| a.max(v.abs()));
                    let idx = i * o.t.len() + j;
                    assert!(
                        (m1[idx] - q.m1).abs() <= 1e-14 * scale,
                        "{} {}",
                        m1[idx],
                        q.m1
                    );
                    assert!(
                        (m2[idx] - q.m2).abs() <= 1e-14 * scale,
                        "{} {}",
                        m2[idx],
                        q.m2
                    );
                }
            }
        }
    }

    #[test]
    fn results_do_not_depend_on_the_thread_count() {
        let o = owned(97, 301);
        let b = batch(&o);
        let pool = |k| {
            rayon::ThreadPoolBuilder::new()
                .num_threads(k)
                .build()
                .unwrap()
        };
        let one = pool(1).install(|| run(&b, Frame::Platform));
        let two = pool(2).install(|| run(&b, Frame::Platform));
        let five = pool(5).install(|| run(&b, Frame::Platform));
        assert_eq!(one, two);
        assert_eq!(one, five);
    }

    #[test]
    fn bad_inputs_are_errors_not_panics() {
        let err = |o: &Owned, len1: usize| {
            let (mut m1, mut m2) = (vec![0.0; len1], vec![0.0; 50]);
            let out = InverseOut {
                m1: &mut m1,
                m2: &mut m2,
                terms: None,
            };
            inverse_dynamics(&batch(o), Frame::Inertial, out).unwrap_err()
        };
        let mut o = owned(10, 5);
        o.m2[3] = f64::NAN;
        assert_eq!(
            err(&o, 50).to_string(),
            "m2 = NaN (at index 3): must be positive and finite"
        );
        let mut o = owned(10, 5);
        o.a2 = vec![1.0, 2.0];
        let e = err(&o, 50);
        assert!(matches!(e, Error::Shape { .. }), "{e}");
        let e = err(&owned(10, 5), 49);
        assert!(matches!(e, Error::Shape { .. }), "{e}");
    }

    #[test]
    fn times_must_be_non_empty_finite_and_strictly_increasing() {
        let cases: [(&[f64], Option<usize>); 7] = [
            (&[], None),
            (&[0.0, 1.0, 1.0], Some(2)),
            (&[0.0, 2.0, 1.0, 3.0], Some(2)),
            (&[3.0, 2.0, 1.0], Some(1)),
            (&[0.0, f64::NAN, 1.0], Some(1)),
            (&[0.0, 1.0, f64::INFINITY], Some(2)),
            (&[0.0, -0.0], Some(1)),
        ];
        for (t, index) in cases {
            let e = check_times("t", t, 1).unwrap_err();
            match (e, index) {
                (Error::Shape { got: 0, .. }, None) => {}
                (Error::Parameter { index: Some(i), .. }, Some(j)) => assert_eq!(i, j, "{t:?}"),
                (e, _) => panic!("{t:?}: {e}"),
            }
        }
        assert!(check_times("t", &[0.5], 1).is_ok());
        assert!(matches!(
            check_times("t", &[0.5], 2),
            Err(Error::Shape { got: 1, .. })
        ));
    }

    #[test]
    fn shared_columns_are_validated_once_whatever_n() {
        // usize::MAX / 2 designs of shared values: one visit, not a loop over n.
        let arm = ArmColumns::homogeneous(&[1.0], &[1.0], &[1.0], &[1.0]);
        assert!(arm.validate(usize::MAX / 2).is_ok());
        let bad = ArmColumns::homogeneous(&[1.0], &[1.0], &[-1.0], &[1.0]);
        assert!(bad.validate(usize::MAX / 2).is_err());
        let t = [0.0, 1.0, 2.0];
        let motion = MotionBatch {
            n: usize::MAX / 2,
            motion: MotionColumns::Cycloidal(CycloidalColumns {
                a1: &[1.0],
                a2: &[1.0],
                w0: &[1.0],
            }),
            t: &t,
        };
        // n * T overflows: refused as a memory error, before anything is allocated.
        assert!(matches!(motion.validate(), Err(Error::Memory { .. })));
    }

    #[test]
    fn a_raised_stop_flag_cancels_and_extreme_inputs_are_named() {
        let o = owned(40, 200);
        let b = batch(&o);
        let stop = Stop::new();
        stop.raise();
        let (mut m1, mut m2) = (vec![0.0; 8000], vec![0.0; 8000]);
        let out = InverseOut {
            m1: &mut m1,
            m2: &mut m2,
            terms: None,
        };
        let e = inverse_dynamics_until(&b, Frame::Inertial, out, &stop).unwrap_err();
        assert_eq!(e, Error::Cancelled);
        // Design 7 spins at 1e200 rad/s: its torques overflow, the error names it.
        let mut o = owned(40, 200);
        o.omega[7] = 1e200;
        let b = batch(&o);
        let out = InverseOut {
            m1: &mut m1,
            m2: &mut m2,
            terms: None,
        };
        match inverse_dynamics(&b, Frame::Inertial, out).unwrap_err() {
            Error::NonFinite {
                design,
                sample,
                hint,
                ..
            } => {
                assert_eq!((design, sample), (7, 0));
                assert!(hint.contains("omega = 1e200"), "{hint}");
            }
            e => panic!("{e}"),
        }
    }

    #[test]
    fn an_arm_reaching_the_centre_of_a_central_field_is_refused() {
        let o = owned(3, 5);
        let mut b = batch(&o);
        // l1 up to 0.52, l2 = 1: reach about 1.5 against a radius of 1.5 for design 2 only.
        let radius = [100.0, 100.0, 1.5];
        b.platform = PlatformColumns {
            radius: &radius,
            gradient_mu: Some(&[1.0]),
            ..b.platform
        };
        b.motion.n = 3;
        match b.validate().unwrap_err() {
            Error::Parameter {
                name, index, value, ..
            } => assert_eq!((name.as_str(), index, value), ("radius", Some(2), 1.5)),
            e => panic!("{e}"),
        }
    }

    #[test]
    fn terms_add_up_to_the_torques() {
        let o = owned(7, 40);
        let b = batch(&o);
        let len = b.motion.samples();
        let (mut m1, mut m2) = (vec![0.0; len], vec![0.0; len]);
        let nt = TERM_NAMES.len();
        let mut parts = vec![vec![0.0; len]; 2 * nt];
        let out = InverseOut {
            m1: &mut m1,
            m2: &mut m2,
            terms: Some(parts.iter_mut().map(|p| p.as_mut_slice()).collect()),
        };
        inverse_dynamics(&b, Frame::Platform, out).unwrap();
        for i in 0..len {
            let s1: f64 = (0..nt).map(|k| parts[2 * k][i]).sum();
            let s2: f64 = (0..nt).map(|k| parts[2 * k + 1][i]).sum();
            assert!((s1 - m1[i]).abs() < 1e-12 && (s2 - m2[i]).abs() < 1e-12);
        }
    }

    #[test]
    fn frames_agree_with_gradient_spin_up_and_payload() {
        let o = owned(9, 64);
        let mut b = batch(&o);
        b.arm.payload = Some(&[0.4]);
        let (r, mu): (f64, f64) = (6771e3, 3.986004418e14);
        let (w, rr, gx, mus) = ([(mu / (r * r * r)).sqrt()], [r], [-mu / (r * r)], [mu]);
        b.platform = PlatformColumns {
            omega: &w,
            omega_dot: &[0.0],
            radius: &rr,
            gx: &gx,
            gy: &[0.0],
            spin_duration: Some(&[0.6]),
            gradient_mu: Some(&mus),
        };
        let (i1, i2) = run(&b, Frame::Inertial);
        let (p1, p2) = run(&b, Frame::Platform);
        let scale = i1.iter().chain(&i2).fold(1.0f64, |a, v| a.max(v.abs()));
        for k in 0..i1.len() {
            assert!((i1[k] - p1[k]).abs() < 1e-13 * scale, "{} {}", i1[k], p1[k]);
            assert!((i2[k] - p2[k]).abs() < 1e-13 * scale, "{} {}", i2[k], p2[k]);
        }
        // The gradient changes the torques (by a tiny amount at this size).
        b.platform.gradient_mu = None;
        let (u1, _) = run(&b, Frame::Inertial);
        let diff = i1
            .iter()
            .zip(&u1)
            .fold(0.0f64, |a, (x, y)| a.max((x - y).abs()));
        assert!(diff > 1e-9 && diff < 1e-4, "{diff}");
    }

    #[test]
    fn shared_motion_cache_gives_the_same_bits() {
        // All designs share the law (a2 of length 1): the cache is used; a one-design batch
        // computes the law itself. Odd sizes put segment starts off the lane blocks.
        // With one amplitude for all, the whole motion is shared; with amplitudes per design,
        // only the law's clock (sin, cos of w0 t).
        for a2 in [vec![2.0], (0..13).map(|i| 0.5 + 0.2 * i as f64).collect()] {
            shared_case(a2);
        }
    }

    fn shared_case(a2: Vec<f64>) {
        let mut o = owned(13, 333);
        o.a2 = a2;
        let b = batch(&o);
        assert!(b.motion.shared().is_some());
        for frame in [Frame::Inertial, Frame::Platform] {
            let (m1, m2) = run(&b, frame);
            for i in [0, 5, 12] {
                let one = Batch {
                    arm: ArmColumns {
                        l1: &o.l1[i..i + 1],
                        m2: &o.m2[i..i + 1],
                        ..b.arm
                    },
                    platform: PlatformColumns {
                        omega: &o.omega[i..i + 1],
                        ..b.platform
                    },
                    motion: MotionBatch {
                        n: 1,
                        motion: match b.motion.motion {
                            MotionColumns::Cycloidal(law) if law.a2.len() > 1 => {
                                MotionColumns::Cycloidal(CycloidalColumns {
                                    a2: &o.a2[i..i + 1],
                                    ..law
                                })
                            }
                            other => other,
                        },
                        ..b.motion
                    },
                };
                assert!(one.motion.shared().is_none());
                let (s1, s2) = run(&one, frame);
                let row = i * o.t.len()..(i + 1) * o.t.len();
                assert_eq!(&m1[row.clone()], &s1[..]);
                assert_eq!(&m2[row], &s2[..]);
            }
        }
    }
}
