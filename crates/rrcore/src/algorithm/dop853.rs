//! DOP853: Hairer's explicit Runge–Kutta method of order 8 with its 5th- and 3rd-order error
//! estimators and 7th-order dense output (E. Hairer, S. P. Nørsett, G. Wanner, Solving
//! Ordinary Differential Equations I, 2nd ed., Sec. II.10; the coefficients as in Hairer's
//! `dop853.f` and SciPy's `scipy/integrate/_ivp/dop853_coefficients.py`).
//!
//! Twelve stages a step (the thirteenth, `f(t + h, y1)`, is the next step's first: first same
//! as last), three more only on steps that hold an output time strictly inside them. The step
//! size control is SciPy's `DOP853` (safety 0.9, factors 0.2 to 10, exponent 1/8) on Hairer's
//! error norm, so step counts are comparable with `solve_ivp(method="DOP853")`.

use super::integrate::{adaptive_start, step_guard, Failure, Ode, Stats, Tolerances};
use super::start_step::initial_step;
use crate::error::Stop;

#[allow(clippy::excessive_precision)] // the constants as Hairer publishes them
pub(crate) mod tableau {
    /// Nodes `c_i` of the 16 stages (12 of the step, the FSAL stage 12 at `c = 1`, 3 for the
    /// dense output).
    pub(crate) const C: [f64; 16] = [
        0.0,
        0.526001519587677318785587544488e-01,
        0.789002279381515978178381316732e-01,
        0.118350341907227396726757197510,
        0.281649658092772603273242802490,
        0.333333333333333333333333333333,
        0.25,
        0.307692307692307692307692307692,
        0.651282051282051282051282051282,
        0.6,
        0.857142857142857142857142857142,
        1.0,
        1.0,
        0.1,
        0.2,
        0.777777777777777777777777777778,
    ];
    /// The nonzero `a_ij` of each stage as `(j, a_ij)`; row 12 is the solution's weights `b_j`.
    pub(crate) const A: [&[(usize, f64)]; 16] = [
        &[],
        &[(0, 5.26001519587677318785587544488e-2)],
        &[
            (0, 1.97250569845378994544595329183e-2),
            (1, 5.91751709536136983633785987549e-2),
        ],
        &[
            (0, 2.95875854768068491816892993775e-2),
            (2, 8.87627564304205475450678981324e-2),
        ],
        &[
            (0, 2.41365134159266685502369798665e-1),
            (2, -8.84549479328286085344864962717e-1),
            (3, 9.24834003261792003115737966543e-1),
        ],
        &[
            (0, 3.7037037037037037037037037037e-2),
            (3, 1.70828608729473871279604482173e-1),
            (4, 1.25467687566822425016691814123e-1),
        ],
        &[
            (0, 3.7109375e-2),
            (3, 1.70252211019544039314978060272e-1),
            (4, 6.02165389804559606850219397283e-2),
            (5, -1.7578125e-2),
        ],
        &[
            (0, 3.70920001185047927108779319836e-2),
            (3, 1.70383925712239993810214054705e-1),
            (4, 1.07262030446373284651809199168e-1),
            (5, -1.53194377486244017527936158236e-2),
            (6, 8.27378916381402288758473766002e-3),
        ],
        &[
            (0, 6.24110958716075717114429577812e-1),
            (3, -3.36089262944694129406857109825),
            (4, -8.68219346841726006818189891453e-1),
            (5, 2.75920996994467083049415600797e1),
            (6, 2.01540675504778934086186788979e1),
            (7, -4.34898841810699588477366255144e1),
        ],
        &[
            (0, 4.77662536438264365890433908527e-1),
            (3, -2.48811461997166764192642586468),
            (4, -5.90290826836842996371446475743e-1),
            (5, 2.12300514481811942347288949897e1),
            (6, 1.52792336328824235832596922938e1),
            (7, -3.32882109689848629194453265587e1),
            (8, -2.03312017085086261358222928593e-2),
        ],
        &[
            (0, -9.3714243008598732571704021658e-1),
            (3, 5.18637242884406370830023853209),
            (4, 1.09143734899672957818500254654),
            (5, -8.14978701074692612513997267357),
            (6, -1.85200656599969598641566180701e1),
            (7, 2.27394870993505042818970056734e1),
            (8, 2.49360555267965238987089396762),
            (9, -3.0467644718982195003823669022),
        ],
        &[
            (0, 2.27331014751653820792359768449),
            (3, -1.05344954667372501984066689879e1),
            (4, -2.00087205822486249909675718444),
            (5, -1.79589318631187989172765950534e1),
            (6, 2.79488845294199600508499808837e1),
            (7, -2.85899827713502369474065508674),
            (8, -8.87285693353062954433549289258),
            (9, 1.23605671757943030647266201528e1),
            (10, 6.43392746015763530355970484046e-1),
        ],
        &[
            (0, 5.42937341165687622380535766363e-2),
            (5, 4.45031289275240888144113950566),
            (6, 1.89151789931450038304281599044),
            (7, -5.8012039600105847814672114227),
            (8, 3.1116436695781989440891606237e-1),
            (9, -1.52160949662516078556178806805e-1),
            (10, 2.01365400804030348374776537501e-1),
            (11, 4.47106157277725905176885569043e-2),
        ],
        &[
            (0, 5.61675022830479523392909219681e-2),
            (6, 2.53500210216624811088794765333e-1),
            (7, -2.46239037470802489917441475441e-1),
            (8, -1.24191423263816360469010140626e-1),
            (9, 1.5329179827876569731206322685e-1),
            (10, 8.20105229563468988491666602057e-3),
            (11, 7.56789766054569976138603589584e-3),
            (12, -8.298e-3),
        ],
        &[
            (0, 3.18346481635021405060768473261e-2),
            (5, 2.83009096723667755288322961402e-2),
            (6, 5.35419883074385676223797384372e-2),
            (7, -5.49237485713909884646569340306e-2),
            (10, -1.08347328697249322858509316994e-4),
            (11, 3.82571090835658412954920192323e-4),
            (12, -3.40465008687404560802977114492e-4),
            (13, 1.41312443674632500278074618366e-1),
        ],
        &[
            (0, -4.28896301583791923408573538692e-1),
            (5, -4.69762141536116384314449447206),
            (6, 7.68342119606259904184240953878),
            (7, 4.06898981839711007970213554331),
            (8, 3.56727187455281109270669543021e-1),
            (12, -1.39902416515901462129418009734e-3),
            (13, 2.9475147891527723389556272149),
            (14, -9.15095847217987001081870187138),
        ],
    ];
    /// The third-order estimator's weights `bhh` (Hairer's), subtracted from `b` at stages 0, 8, 11.
    pub(crate) const BHH: [(usize, f64); 3] = [
        (0, 0.244094488188976377952755905512),
        (8, 0.733846688281611857341361741547),
        (11, 0.220588235294117647058823529412e-1),
    ];
    /// The fifth-order error estimator's weights `er` (nonzero at stages 0 and 5..=11).
    pub(crate) const E5: [(usize, f64); 8] = [
        (0, 0.1312004499419488073250102996e-1),
        (5, -0.1225156446376204440720569753e+1),
        (6, -0.4957589496572501915214079952),
        (7, 0.1664377182454986536961530415e+1),
        (8, -0.3503288487499736816886487290),
        (9, 0.3341791187130174790297318841),
        (10, 0.8192320648511571246570742613e-1),
        (11, -0.2235530786388629525884427845e-1),
    ];
    /// The dense output's coefficients `d_4..d_7` (rows) over the 16 stages (nonzero at 0, 5..=15).
    pub(crate) const D: [[(usize, f64); 12]; 4] = [
        [
            (0, -0.84289382761090128651353491142e+1),
            (5, 0.56671495351937776962531783590),
            (6, -0.30689499459498916912797304727e+1),
            (7, 0.23846676565120698287728149680e+1),
            (8, 0.21170345824450282767155149946e+1),
            (9, -0.87139158377797299206789907490),
            (10, 0.22404374302607882758541771650e+1),
            (11, 0.63157877876946881815570249290),
            (12, -0.88990336451333310820698117400e-1),
            (13, 0.18148505520854727256656404962e+2),
            (14, -0.91946323924783554000451984436e+1),
            (15, -0.44360363875948939664310572000e+1),
        ],
        [
            (0, 0.10427508642579134603413151009e+2),
            (5, 0.24228349177525818288430175319e+3),
            (6, 0.16520045171727028198505394887e+3),
            (7, -0.37454675472269020279518312152e+3),
            (8, -0.22113666853125306036270938578e+2),
            (9, 0.77334326684722638389603898808e+1),
            (10, -0.30674084731089398182061213626e+2),
            (11, -0.93321305264302278729567221706e+1),
            (12, 0.15697238121770843886131091075e+2),
            (13, -0.31139403219565177677282850411e+2),
            (14, -0.93529243588444783865713862664e+1),
            (15, 0.35816841486394083752465898540e+2),
        ],
        [
            (0, 0.19985053242002433820987653617e+2),
            (5, -0.38703730874935176555105901742e+3),
            (6, -0.18917813819516756882830838328e+3),
            (7, 0.52780815920542364900561016686e+3),
            (8, -0.11573902539959630126141871134e+2),
            (9, 0.68812326946963000169666922661e+1),
            (10, -0.10006050966910838403183860980e+1),
            (11, 0.77771377980534432092869265740),
            (12, -0.27782057523535084065932004339e+1),
            (13, -0.60196695231264120758267380846e+2),
            (14, 0.84320405506677161018159903784e+2),
            (15, 0.11992291136182789328035130030e+2),
        ],
        [
            (0, -0.25693933462703749003312586129e+2),
            (5, -0.15418974869023643374053993627e+3),
            (6, -0.23152937917604549567536039109e+3),
            (7, 0.35763911791061412378285349910e+3),
            (8, 0.93405324183624310003907691704e+2),
            (9, -0.37458323136451633156875139351e+2),
            (10, 0.10409964950896230045147246184e+3),
            (11, 0.29840293426660503123344363579e+2),
            (12, -0.43533456590011143754432175058e+2),
            (13, 0.96324553959188282948394950600e+2),
            (14, -0.39177261675615439165231486172e+2),
            (15, -0.14972683625798562581422125276e+3),
        ],
    ];
}

use tableau::{A, BHH, C, D, E5};

/// The 16 stage derivatives of a step (0-11 the step's, 12 `f(t + h, y1)`, 13-15 the dense
/// output's).
type Stages<const N: usize> = [[f64; N]; 16];

// The loops of this file index their arrays instead of zipping iterators: inside the
// dispatched kernel (the whole integration inlined into one function) LLVM stops inlining
// the iterator adapters (`Zip::new` showed up as calls in `perf`), so plain loops are faster.

/// `sum_j a_j k_j` over the sparse row `row`, stage by stage: the states' sums are independent
/// chains (and vector lanes), where a sum per state would be one long chain after another.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // see above
fn combine<const N: usize>(row: &[(usize, f64)], k: &Stages<N>) -> [f64; N] {
    let mut s = [0.0; N];
    for &(j, a) in row {
        for i in 0..N {
            s[i] += a * k[j][i];
        }
    }
    s
}

/// `y + h * sum_j a_j k_j` over the sparse row `row` (the sum first, then one multiply by `h`).
#[inline(always)]
#[allow(clippy::needless_range_loop)] // see above
fn stage<const N: usize>(y: &[f64; N], h: f64, row: &[(usize, f64)], k: &Stages<N>) -> [f64; N] {
    let mut out = *y;
    let s = combine(row, k);
    for i in 0..N {
        out[i] += h * s[i];
    }
    out
}

/// Hairer's error norm of DOP853: the fifth-order estimate `err5`, damped where the
/// third-order one `err3` is much smaller (`|h| err5^2 / sqrt(err5^2 + 0.01 err3^2)`), both
/// scaled by `atol + rtol max(|y0|, |y1|)` (RMS over the states). `b` is `sum_j b_j k_j`.
#[inline(always)]
fn error_norm<const N: usize>(
    k: &Stages<N>,
    b: &[f64; N],
    y0: &[f64; N],
    y1: &[f64; N],
    h: f64,
    tol: &Tolerances,
) -> f64 {
    let (mut s5, mut s3) = (0.0, 0.0);
    let e5s = combine(&E5, k);
    let mut e3s = *b;
    for &(j, e) in &BHH {
        for i in 0..N {
            e3s[i] -= e * k[j][i];
        }
    }
    for i in 0..N {
        let sc = tol.atol + tol.rtol * y0[i].abs().max(y1[i].abs());
        let (e5, e3) = (e5s[i], e3s[i]);
        s5 += (e5 / sc) * (e5 / sc);
        s3 += (e3 / sc) * (e3 / sc);
    }
    if s5 == 0.0 && s3 == 0.0 {
        return 0.0;
    }
    h.abs() * s5 / ((s5 + 0.01 * s3) * N as f64).sqrt()
}

/// The seventh-order dense output of an accepted step from `(t, y0)` to `y1` (with
/// `k[12] = f(t + h, y1)` set): three more stages, then the coefficients `F_0..F_6` of
/// `y(t + theta h) = y0 + theta (F0 + (1-theta) (F1 + theta (F2 + (1-theta) (F3 + ...))))`.
#[inline(always)]
fn dense_coefficients<const N: usize>(
    f: &impl Ode<N>,
    t: f64,
    y0: &[f64; N],
    y1: &[f64; N],
    h: f64,
    k: &mut Stages<N>,
) -> [[f64; N]; 7] {
    for s in 13..16 {
        k[s] = f.rhs(t + C[s] * h, &stage(y0, h, A[s], k));
    }
    let mut c = [[0.0; N]; 7];
    for i in 0..N {
        let dy = y1[i] - y0[i];
        c[0][i] = dy;
        c[1][i] = h * k[0][i] - dy;
        c[2][i] = 2.0 * dy - h * (k[12][i] + k[0][i]);
    }
    for r in 0..4 {
        let s = combine(&D[r], k);
        for i in 0..N {
            c[3 + r][i] = h * s[i];
        }
    }
    c
}

/// The step factor after an accepted step of error `err` (SciPy's: safety 0.9, at most 10, at
/// most 1 right after a rejection). Shared with the lanes' stepper
/// ([`super::dop853_lanes`]), so that a lane takes this integrator's steps bit for bit.
#[inline(always)]
pub(crate) fn accept_factor(err: f64, rejected_last: bool) -> f64 {
    let fac = if err == 0.0 {
        10.0
    } else {
        (0.9 * err.powf(-1.0 / 8.0)).min(10.0)
    };
    if rejected_last {
        fac.min(1.0)
    } else {
        fac
    }
}

/// The step factor after a rejected step of error `err` (safety 0.9, at least 0.2); shared
/// with the lanes' stepper as [`accept_factor`] is.
#[inline(always)]
pub(crate) fn reject_factor(err: f64) -> f64 {
    (0.9 * err.powf(-1.0 / 8.0)).max(0.2)
}

/// The dense output at `theta` in `[0, 1]` of the step from `y0` (see [`dense_coefficients`]).
#[inline(always)]
pub(crate) fn dense_at<const N: usize>(c: &[[f64; N]; 7], y0: &[f64; N], theta: f64) -> [f64; N] {
    let th1 = 1.0 - theta;
    let mut out = [0.0; N];
    for i in 0..N {
        // Written out: a loop over the factors kept its branch per term.
        let v = c[5][i] + theta * c[6][i];
        let v = c[4][i] + th1 * v;
        let v = c[3][i] + theta * v;
        let v = c[2][i] + th1 * v;
        let v = c[1][i] + theta * v;
        let v = c[0][i] + th1 * v;
        out[i] = y0[i] + theta * v;
    }
    out
}

/// Stages 1 to 11 of a step of size `h` from `(t, y)` (with `k[0] = f(t, y)` set): returns
/// `b.k` (kept for the third-order estimate) and the eighth-order solution `y + h b.k`.
#[inline(always)]
fn stages<const N: usize>(
    f: &impl Ode<N>,
    t: f64,
    y: &[f64; N],
    h: f64,
    k: &mut Stages<N>,
) -> ([f64; N], [f64; N]) {
    for s in 1..12 {
        k[s] = f.rhs(t + C[s] * h, &stage(y, h, A[s], k));
    }
    let b = combine(A[12], k);
    let mut y1 = *y;
    for i in 0..N {
        y1[i] += h * b[i];
    }
    (b, y1)
}

/// One DOP853 step of size `h` from `(t, y)` without error control: the eighth-order
/// solution, and the dense output at `theta` in `[0, 1]` of the step (for checking the
/// method's orders).
pub fn dop853_step<const N: usize>(
    f: &impl Ode<N>,
    t: f64,
    y: &[f64; N],
    h: f64,
    theta: f64,
) -> ([f64; N], [f64; N]) {
    let mut k: Stages<N> = [[0.0; N]; 16];
    k[0] = f.rhs(t, y);
    let (_, y1) = stages(f, t, y, h, &mut k);
    k[12] = f.rhs(t + h, &y1);
    let c = dense_coefficients(f, t, y, &y1, h, &mut k);
    (y1, dense_at(&c, y, theta))
}

/// Adaptive DOP853 from `t[0]` to the last output time, as [`super::integrate::dopri5`]:
/// steps chosen by the error estimate alone (the last one ends at `t[last]`), the states at
/// the output times from the seventh-order dense output (exact at a step's end), `out(j, y)`
/// receiving the state at `t[j]`. A trial step that is not finite is rejected and retried
/// five times shorter. Fails when the step budget `max_steps` (accepted + rejected) is
/// exceeded, the step underflows, and with the reason [`INTERRUPTED`] once `stop` is raised.
#[inline(always)]
pub fn dop853<const N: usize>(
    f: &impl Ode<N>,
    t: &[f64],
    y0: [f64; N],
    tol: &Tolerances,
    stop: &Stop,
    mut out: impl FnMut(usize, &[f64; N]),
) -> Result<Stats, Failure> {
    let (t0, t_end) = (t[0], t[t.len() - 1]);
    let mut stats = Stats::default();
    let mut y = y0;
    if !adaptive_start("dop853", t, &y, tol, &mut out)? {
        return Ok(stats);
    }
    let mut k: Stages<N> = [[0.0; N]; 16];
    k[0] = f.rhs(t0, &y);
    let mut h = initial_step(f, t0, &y, &k[0], tol, t_end - t0, 1.0 / 8.0);
    stats.evaluations += 2;
    let mut tc = t0;
    let mut next = 1; // next output index
    let mut rejected_last = false;
    while next < t.len() {
        step_guard(&stats, tc, h, tol, stop)?;
        let last = tc + h >= t_end;
        let h_try = if last { t_end - tc } else { h };
        let (b, y1) = stages(f, tc, &y, h_try, &mut k);
        let t1 = if last { t_end } else { tc + h_try };
        k[12] = f.rhs(t1, &y1);
        stats.evaluations += 12;
        let err = error_norm(&k, &b, &y, &y1, h_try, tol);
        if !err.is_finite() || !y1.iter().chain(&k[12]).all(|v| v.is_finite()) {
            // A non-finite trial is treated as a failed step: shrink and retry.
            stats.rejected += 1;
            h = 0.2 * h_try;
            rejected_last = true;
            continue;
        }
        if err <= 1.0 {
            stats.accepted += 1;
            // The dense output's three extra stages only for a step with an output inside.
            let mut dense: Option<[[f64; N]; 7]> = None;
            while next < t.len() && (t[next] <= t1 || last) {
                let yo = if t[next] == t1 {
                    y1 // exact at the step's end
                } else {
                    // No closure here (`get_or_insert_with`): a closure is compiled apart from
                    // the dispatched kernel, with the baseline's software FMA.
                    let c = match dense {
                        Some(c) => c,
                        None => {
                            stats.evaluations += 3;
                            let c = dense_coefficients(f, tc, &y, &y1, h_try, &mut k);
                            dense = Some(c);
                            c
                        }
                    };
                    dense_at(&c, &y, (t[next] - tc) / h_try)
                };
                out(next, &yo);
                next += 1;
            }
            y = y1;
            k[0] = k[12]; // first same as last
            tc = t1;
            h = (h_try * accept_factor(err, rejected_last)).min(tol.max_step);
            rejected_last = false;
        } else {
            stats.rejected += 1;
            h = h_try * reject_factor(err);
            rejected_last = true;
        }
    }
    Ok(stats)
}

#[cfg(test)]
#[path = "dop853_tests.rs"]
mod tests;
