//! Tests of DOP853 against closed forms: the orders of the step and of its dense output on a
//! nonlinear non-autonomous problem, tolerance and dense output on the oscillator, budget,
//! Stop and blow-up failures.

use super::*;
use crate::algorithm::integrate::{dopri5, INTERRUPTED};
use crate::algorithm::test_cases::{oscillator_tolerances, times, Osc};
use crate::error::NEVER;

/// `y' = -2 t y^2`, `y(0) = 1`: `y = 1 / (1 + t^2)` (nonlinear and time-dependent, so every
/// order condition counts, unlike a linear test problem).
struct Rational;
impl Ode<1> for Rational {
    fn rhs(&self, t: f64, y: &[f64; 1]) -> [f64; 1] {
        [-2.0 * t * y[0] * y[0]]
    }
}
fn rational(t: f64) -> f64 {
    1.0 / (1.0 + t * t)
}

#[test]
fn the_fixed_step_error_falls_as_h_to_the_eighth() {
    // Global error over [0, 3] with n equal steps.
    let err = |n: usize| {
        let h = 3.0 / n as f64;
        let mut y = [1.0];
        for i in 0..n {
            y = dop853_step(&Rational, i as f64 * h, &y, h, 0.0).0;
        }
        (y[0] - rational(3.0)).abs()
    };
    let slope = (err(12) / err(24)).log2();
    assert!(
        (7.6..8.6).contains(&slope),
        "{slope}: {:e} {:e}",
        err(12),
        err(24)
    );
}

#[test]
fn the_dense_output_is_of_order_seven() {
    // One step from t = 0.4 of size h: the dense output's error at theta (local, so h^8 for
    // an interpolant of order 7) at several theta; the end point is the step's own solution.
    for theta in [0.13, 0.5, 0.81] {
        let err = |h: f64| {
            let (_, yd) = dop853_step(&Rational, 0.4, &[rational(0.4)], h, theta);
            (yd[0] - rational(0.4 + theta * h)).abs()
        };
        let slope = (err(0.4) / err(0.2)).log2();
        assert!((7.4..8.8).contains(&slope), "theta {theta}: {slope}");
    }
    let (y1, yd) = dop853_step(&Rational, 0.4, &[rational(0.4)], 0.3, 1.0);
    assert!((y1[0] - yd[0]).abs() < 1e-15);
    let (_, y0) = dop853_step(&Rational, 0.4, &[rational(0.4)], 0.3, 0.0);
    assert_eq!(y0[0], rational(0.4));
}

#[test]
fn dop853_meets_its_tolerance_between_steps_with_fewer_steps_than_dopri5() {
    for tol in oscillator_tolerances() {
        let rtol = tol.rtol;
        // 997 output times over 20 s: most fall strictly inside steps (dense output).
        let t = times(997, 20.0);
        let mut worst: f64 = 0.0;
        let s853 = dop853(&Osc, &t, [1.0, 0.0], &tol, &NEVER, |j, y| {
            worst = worst
                .max((y[0] - t[j].cos()).abs())
                .max((y[1] + t[j].sin()).abs());
        })
        .unwrap();
        assert!(worst < 200.0 * rtol, "rtol {rtol}: {worst:e}");
        assert!(s853.accepted < 997 / 4, "{s853:?}");
        let s5 = dopri5(&Osc, &t, [1.0, 0.0], &tol, &NEVER, |_, _| {}).unwrap();
        assert!(2 * s853.accepted < s5.accepted, "{s853:?} vs {s5:?}");
        // 12 a step, 2 to start, 3 more on each step that holds an output.
        let steps = s853.accepted + s853.rejected;
        assert!(
            s853.evaluations >= 12 * steps + 2 && s853.evaluations <= 15 * steps + 2,
            "{s853:?}"
        );
    }
}

#[test]
fn the_nonlinear_problem_meets_its_tolerance() {
    let tol = Tolerances {
        rtol: 1e-11,
        atol: 1e-13,
        ..Tolerances::default()
    };
    let t = times(101, 10.0);
    let mut worst: f64 = 0.0;
    dop853(&Rational, &t, [1.0], &tol, &NEVER, |j, y| {
        worst = worst.max((y[0] - rational(t[j])).abs());
    })
    .unwrap();
    assert!(worst < 1e-10, "{worst:e}");
}

#[test]
fn budget_stop_and_blow_up_are_failures() {
    let tol = |max_steps| Tolerances {
        max_steps,
        ..Tolerances::default()
    };
    // The failure of the oscillator over `t` (its outputs unused).
    let fails = |t: &[f64], tol: &Tolerances, stop: &Stop| {
        dop853(&Osc, t, [1.0, 0.0], tol, stop, |_, _| {}).unwrap_err()
    };
    let e = fails(&times(5, 100.0), &tol(3), &NEVER);
    assert_eq!(e.reason, "max_steps = 3 exceeded");
    let capped = Tolerances {
        max_step: 1e-3,
        max_steps: 10_000,
        ..Tolerances::default()
    };
    let e = fails(&times(3, 100.0), &capped, &NEVER);
    assert!(
        e.reason.contains("dop853 needs at least 1.000e5 steps"),
        "{e:?}"
    );
    let stop = Stop::new();
    stop.raise();
    let e = fails(&times(3, 1.0), &tol(100), &stop);
    assert_eq!(e.reason, INTERRUPTED);
    // y' = y^2 from y(0) = 1 blows up at t = 1: the steps shrink towards it until they
    // underflow (the numerical solution may cross the pole by a few ulps of t), far from 2.
    struct Blow;
    impl Ode<1> for Blow {
        fn rhs(&self, _t: f64, y: &[f64; 1]) -> [f64; 1] {
            [y[0] * y[0]]
        }
    }
    let mut reached: f64 = 0.0;
    let e = dop853(
        &Blow,
        &times(21, 2.0),
        [1.0],
        &tol(100_000),
        &NEVER,
        |j, _| reached = j as f64 * 0.1,
    )
    .unwrap_err();
    assert!(
        (e.t - 1.0).abs() < 1e-6 && reached <= 1.0 + 1e-12,
        "{e:?}, {reached}"
    );
    assert!(e.reason.contains("underflow"), "{e:?}");
}
