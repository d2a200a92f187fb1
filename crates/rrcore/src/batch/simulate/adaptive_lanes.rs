//! dopri5 and DOP853 over many designs in lanes (docs/theory.md §21): [`ADAPTIVE_LANES`]
//! designs share each right-hand side, each lane with its own time, step, acceptance and
//! output times ([`crate::algorithm::integrate_lanes`]). A lane's right-hand side is the
//! scalar path's ([`super::scalar`]) operation for operation, with the same polynomial
//! `sin_cos`, so each design's result is the one-design path's bit for bit, whoever its
//! neighbours are. The torque sources are those of the RK4 lanes (none, feedforward,
//! tracking) without the gravity gradient or drives.

use super::inputs::{Method, Row, SimBatch};
use super::lanes::jacobi_series;
use super::scalar::law_state;
use crate::algorithm::accelerations::accelerations_trig;
use crate::algorithm::dop853_lanes::Dop853Lanes;
use crate::algorithm::dopri5_lanes::Dopri5Lanes;
use crate::algorithm::integrate::{Failure, Stats, Tolerances};
use crate::algorithm::integrate_lanes::{integrate_lanes, LaneOde, LaneProblem};
use crate::algorithm::inverse::{Torques, Trig};
use crate::algorithm::torque::{feedforward, tracking, Gains};
use crate::columns::at;
use crate::error::Stop;
use crate::lanes::real::{Lanes, Real};
use crate::lanes::simd;
use crate::model::motion::CycloidalParams;
use crate::model::{platform_state, Coeffs, Law, Platform, PlatformState, State};

/// Designs integrated together (one AVX-512 register, two AVX2 ones, per value).
pub(super) const ADAPTIVE_LANES: usize = 8;

/// Designs per parallel task: a lane that finishes takes the next design of its chunk.
pub(super) const ADAPTIVE_CHUNK: usize = 64;

const W: usize = ADAPTIVE_LANES;

/// The platforms of the lanes: their parameters in lanes, and each lane's own platform (for
/// a spin-up, whose scalar state uses libm's `sin_cos`: evaluated per lane, as the scalar
/// path does).
#[derive(Clone, Copy)]
struct Platforms {
    omega: Lanes<W>,
    omega_dot: Lanes<W>,
    radius: Lanes<W>,
    gx: Lanes<W>,
    gy: Lanes<W>,
    each: [Platform; W],
    /// Whether any lane spins up.
    spin: bool,
}

impl Platforms {
    fn new() -> Self {
        let z = Lanes::splat(0.0);
        Platforms {
            omega: z,
            omega_dot: z,
            radius: z,
            gx: z,
            gy: z,
            each: [Platform::default(); W],
            spin: false,
        }
    }

    fn set(&mut self, l: usize, p: Platform) {
        self.omega.0[l] = p.omega;
        self.omega_dot.0[l] = p.omega_dot;
        self.radius.0[l] = p.radius;
        self.gx.0[l] = p.gx;
        self.gy.0[l] = p.gy;
        self.each[l] = p;
        self.spin = self.each.iter().any(|p| p.spin_duration > 0.0);
    }

    /// Every lane's platform state at its own time (`Platform::state_at` per lane).
    #[inline(always)]
    fn state(&self, t: Lanes<W>) -> PlatformState<Lanes<W>> {
        if self.spin {
            let s: [PlatformState<f64>; W] = std::array::from_fn(|l| self.each[l].state_at(t.0[l]));
            PlatformState {
                w: Lanes::from_fn(|l| s[l].w),
                wd: Lanes::from_fn(|l| s[l].wd),
                r: Lanes::from_fn(|l| s[l].r),
                gx: Lanes::from_fn(|l| s[l].gx),
                gy: Lanes::from_fn(|l| s[l].gy),
            }
        } else {
            platform_state(
                self.omega,
                self.omega_dot,
                self.radius,
                self.gx,
                self.gy,
                None,
                t,
            )
        }
    }
}

fn set_coeffs(k: &mut Coeffs<Lanes<W>>, l: usize, c: Coeffs<f64>) {
    k.a11.0[l] = c.a11;
    k.a12.0[l] = c.a12;
    k.a22.0[l] = c.a22;
    k.k1.0[l] = c.k1;
    k.k2.0[l] = c.k2;
}

/// The law-based torque of the lanes (feedforward, or tracking with gains).
struct LawLanes {
    laws: [Law; W],
    /// The cycloidal laws' parameters in lanes, when the laws are cycloidal (evaluated in
    /// lanes: the same arithmetic as the scalar `law_state`).
    cycloidal: Option<CycloidalParams<Lanes<W>>>,
    plan_k: Coeffs<Lanes<W>>,
    plan_p: Platforms,
    gains: Option<Gains<Lanes<W>>>,
}

impl LawLanes {
    #[inline(always)]
    fn state(&self, t: Lanes<W>) -> State<Lanes<W>> {
        if let Some(c) = &self.cycloidal {
            return c.state(t);
        }
        let s: [State<f64>; W] = std::array::from_fn(|l| law_state(&self.laws[l], t.0[l]));
        State::from_lanes(&s)
    }
}

/// The designs of one chunk and their lanes: `y = [phi1, phi2, phi1', phi2', work]`.
struct Chunk<'a, 'b, 'c> {
    batch: &'a SimBatch<'a>,
    t_out: &'a [f64],
    first: usize,
    rows: &'b mut [Row<'c>],
    stats: &'b mut [Stats],
    /// The chunk's failure with the lowest design index.
    failure: Option<(usize, Failure)>,
    k: Coeffs<Lanes<W>>,
    platforms: Platforms,
    source: Option<LawLanes>,
}

impl LaneOde<5, W> for Chunk<'_, '_, '_> {
    /// Out of line, compiled once per instruction set ([`ChunkRhs`]): the integrators call it
    /// from five places each (two for the starting steps, the stages, the last stage, the
    /// dense stages), and inlined at each one it made the crate's build take longer than
    /// everything else together; a call costs a few ns against the hundreds of the work.
    #[inline(always)]
    fn rhs(&self, t: Lanes<W>, y: &[Lanes<W>; 5]) -> [Lanes<W>; 5] {
        simd::dispatch(ChunkRhs { chunk: self, t, y })
    }
}

/// One right-hand side of a chunk's lanes, as a dispatched kernel (see [`Chunk::rhs`]).
struct ChunkRhs<'x, 'a, 'b, 'c> {
    chunk: &'x Chunk<'a, 'b, 'c>,
    t: Lanes<W>,
    y: &'x [Lanes<W>; 5],
}

impl simd::Kernel for ChunkRhs<'_, '_, '_, '_> {
    type Output = [Lanes<W>; 5];
    #[inline(always)]
    fn run(self) -> [Lanes<W>; 5] {
        let (t, y) = (self.t, self.y);
        // The scalar `System::rhs` (scalar.rs) in lanes; no gravity gradient here.
        let tr = Trig::new(y[0], y[1]);
        let zero = Lanes::splat(0.0);
        let m = match &self.chunk.source {
            None => Torques { m1: zero, m2: zero },
            Some(s) => {
                let r = s.state(t);
                let pp = s.plan_p.state(t);
                match &s.gains {
                    None => feedforward(&s.plan_k, &pp, &r, &Trig::new(r.phi1, r.phi2), [zero; 2]),
                    Some(g) => tracking(
                        &s.plan_k,
                        &pp,
                        &r,
                        [y[0], y[1]],
                        [y[2], y[3]],
                        *g,
                        &tr,
                        [zero; 2],
                    ),
                }
            }
        };
        let p = self.chunk.platforms.state(t);
        let (q, dq) = ([y[0], y[1]], [y[2], y[3]]);
        let [a1, a2] = accelerations_trig(&self.chunk.k, &p, &tr, q, dq, m, [zero; 2]);
        [y[2], y[3], a1, a2, m.m1 * y[2] + m.m2 * (y[3] - y[2])]
    }
}

impl LaneProblem<5, W> for Chunk<'_, '_, '_> {
    fn load(&mut self, l: usize, item: usize) -> [f64; 5] {
        let (batch, b) = (self.batch, self.first + item);
        set_coeffs(&mut self.k, l, batch.arm.get(b).coeffs());
        self.platforms.set(l, batch.platform.get(b));
        let Some(lt) = batch.torque.law_based() else {
            return self.y0(b);
        };
        if let Some(s) = &mut self.source {
            let law = lt.law.get(b);
            if let (Some(c), Law::Cycloidal(x)) = (&mut s.cycloidal, &law) {
                c.a1.0[l] = x.a1;
                c.a2.0[l] = x.a2;
                c.omega0.0[l] = x.omega0;
                c.phi10.0[l] = x.phi10;
                c.phi20.0[l] = x.phi20;
            }
            s.laws[l] = law;
            set_coeffs(&mut s.plan_k, l, lt.arm.get(b).coeffs());
            s.plan_p.set(l, lt.platform.get(b));
            if let (Some(g), Some(cols)) = (&mut s.gains, lt.gains) {
                g.kp.0[l] = at(cols.kp, b);
                g.kd.0[l] = at(cols.kd, b);
            }
        }
        self.y0(b)
    }

    #[inline(always)]
    fn write(&mut self, item: usize, j: usize, y: &[f64; 5]) {
        let row = &mut self.rows[item];
        // As the scalar path: H is filled in after the integration (`finish`).
        let v = [y[0], y[1], y[2], y[3], 0.0, y[4]];
        for i in 0..6 {
            row[i][j] = v[i];
        }
    }

    fn finish(&mut self, item: usize, result: Result<Stats, Failure>) {
        let b = self.first + item;
        let (k, p) = (self.batch.arm.get(b).coeffs(), self.batch.platform.get(b));
        simd::dispatch(Jacobi {
            k,
            p,
            t: self.t_out,
            row: &mut self.rows[item][..],
        });
        match result {
            Ok(s) => self.stats[item] = s,
            Err(f) => {
                if self.failure.as_ref().is_none_or(|(i, _)| b < *i) {
                    self.failure = Some((b, f));
                }
            }
        }
    }
}

/// A design's Jacobi integral series ([`jacobi_series`]) as a dispatched kernel: `finish` is
/// called outside the integrators' kernel, where its polynomial `sin_cos` would be compiled
/// without FMA and call libm's `fma` (a fifth of a batch's time).
struct Jacobi<'x, 'c> {
    k: Coeffs<f64>,
    p: Platform,
    t: &'x [f64],
    row: &'x mut [&'c mut [f64]],
}

impl simd::Kernel for Jacobi<'_, '_> {
    type Output = ();
    #[inline(always)]
    fn run(self) {
        jacobi_series(&self.k, &self.p, self.t, self.row);
    }
}

impl Chunk<'_, '_, '_> {
    fn y0(&self, b: usize) -> [f64; 5] {
        let batch = self.batch;
        [
            at(batch.q0[0], b),
            at(batch.q0[1], b),
            at(batch.dq0[0], b),
            at(batch.dq0[1], b),
            0.0,
        ]
    }
}

/// Whether the batch can take the adaptive lanes: `method` adaptive, more than one design
/// and more than one output time, the RK4 lanes' torque sources (`lanes`: no sampled torque,
/// gravity gradient or drives, checked by the caller).
pub(super) fn qualifies(batch: &SimBatch<'_>, method: &Method, lanes: bool, t_out: &[f64]) -> bool {
    matches!(method, Method::Dopri5(_) | Method::Dop853(_))
        && lanes
        && batch.n > 1
        && t_out.len() > 1
}

/// The designs `first .. first + rows.len()` integrated by `method` (dopri5 or DOP853) in
/// lanes, writing their rows and step counts; returns the lowest-index failure.
pub(super) struct AdaptiveChunk<'a, 'b, 'c> {
    pub(super) batch: &'a SimBatch<'a>,
    pub(super) t_out: &'a [f64],
    pub(super) method: Method,
    pub(super) stop: &'a Stop,
    pub(super) first: usize,
    pub(super) rows: &'b mut [Row<'c>],
    pub(super) stats: &'b mut [Stats],
}

impl simd::Kernel for AdaptiveChunk<'_, '_, '_> {
    type Output = Option<(usize, Failure)>;
    #[inline(always)]
    fn run(self) -> Self::Output {
        let batch = self.batch;
        let z = Lanes::splat(0.0);
        let zk = Coeffs {
            a11: z,
            a12: z,
            a22: z,
            k1: z,
            k2: z,
        };
        let law_lanes = |law: &crate::columns::LawColumns, gains| LawLanes {
            laws: [law.get(self.first); W],
            cycloidal: matches!(law, crate::columns::LawColumns::Cycloidal(_)).then_some(
                CycloidalParams {
                    a1: z,
                    a2: z,
                    omega0: z,
                    phi10: z,
                    phi20: z,
                },
            ),
            plan_k: zk,
            plan_p: Platforms::new(),
            gains,
        };
        // The gains' lanes are set per design as it is loaded.
        let source = batch.torque.law_based().map(|lt| {
            let gains = lt.gains.map(|g| Gains {
                kp: z,
                kd: z,
                feedforward: g.feedforward,
            });
            law_lanes(&lt.law, gains)
        });
        let items = self.rows.len();
        let mut chunk = Chunk {
            batch,
            t_out: self.t_out,
            first: self.first,
            rows: self.rows,
            stats: self.stats,
            failure: None,
            k: zk,
            platforms: Platforms::new(),
            source,
        };
        let (t, stop) = (self.t_out, self.stop);
        match self.method {
            Method::Dop853(tol) => run(&mut Dop853Lanes::new(), &mut chunk, items, t, &tol, stop),
            Method::Dopri5(tol) => run(&mut Dopri5Lanes::new(), &mut chunk, items, t, &tol, stop),
            Method::Rk4 { .. } => {}
        }
        chunk.failure
    }
}

#[inline(always)]
fn run<M: crate::algorithm::integrate_lanes::LaneMethod<5, W>>(
    m: &mut M,
    chunk: &mut Chunk<'_, '_, '_>,
    items: usize,
    t: &[f64],
    tol: &Tolerances,
    stop: &Stop,
) {
    integrate_lanes(m, chunk, items, t, tol, stop);
}

#[cfg(test)]
#[path = "adaptive_lanes_tests.rs"]
mod tests;
