//! Tests of RK4 and dopri5: the orders, tolerances, budgets and the Stop flag.

use super::*;
use crate::algorithm::test_cases::{oscillator_tolerances, times, Osc};
use crate::error::NEVER;

#[test]
fn rk4_error_falls_as_h_to_the_fourth() {
    let err = |n: usize| {
        let t = times(n, 10.0);
        let mut last = [0.0; 2];
        rk4(&Osc, &t, [1.0, 0.0], None, 1000, &NEVER, |j, y| {
            if j == n - 1 {
                last = *y
            }
        })
        .unwrap();
        (last[0] - 10f64.cos()).abs()
    };
    let slope = (err(101) / err(201)).log2();
    assert!((3.8..4.2).contains(&slope), "{slope}");
}

#[test]
fn dopri5_meets_its_tolerance_and_dense_output_is_accurate() {
    for tol in oscillator_tolerances() {
        let rtol = tol.rtol;
        let t = times(37, 20.0);
        let mut worst: f64 = 0.0;
        let stats = dopri5(&Osc, &t, [1.0, 0.0], &tol, &NEVER, |j, y| {
            worst = worst.max((y[0] - t[j].cos()).abs());
        })
        .unwrap();
        // Global error over 20 s may exceed the local tolerance by a modest factor.
        assert!(worst < 200.0 * rtol, "rtol {rtol}: {worst}");
        assert!(stats.accepted > 0);
    }
}

#[test]
fn max_steps_is_an_error() {
    let tol = Tolerances {
        max_steps: 3,
        ..Tolerances::default()
    };
    let e = dopri5(&Osc, &times(5, 100.0), [1.0, 0.0], &tol, &NEVER, |_, _| {}).unwrap_err();
    assert!(e.reason.contains("max_steps"), "{e:?}");
}

#[test]
fn dopri5_refuses_a_max_step_beyond_its_budget_before_stepping() {
    // Over 100 s, max_step = 1e-3 needs at least 1e5 steps: refused with max_steps 1e4
    // before the right-hand side is called once; accepted (and run) with 2e5.
    let calls = std::cell::Cell::new(0u64);
    let counted = |t: f64, y: &[f64; 2]| {
        calls.set(calls.get() + 1);
        Osc.rhs(t, y)
    };
    struct F<G>(G);
    impl<G: Fn(f64, &[f64; 2]) -> [f64; 2]> Ode<2> for F<G> {
        fn rhs(&self, t: f64, y: &[f64; 2]) -> [f64; 2] {
            (self.0)(t, y)
        }
    }
    let tol = |max_steps| Tolerances {
        max_step: 1e-3,
        max_steps,
        ..Tolerances::default()
    };
    let t = times(3, 100.0);
    let e = dopri5(&F(counted), &t, [1.0, 0.0], &tol(10_000), &NEVER, |_, _| {}).unwrap_err();
    assert!(e.reason.contains("needs at least 1.000e5 steps"), "{e:?}");
    assert_eq!(calls.get(), 0);
    assert!(dopri5(
        &F(counted),
        &t,
        [1.0, 0.0],
        &tol(200_000),
        &NEVER,
        |_, _| {}
    )
    .is_ok());
}

#[test]
fn rk4_refuses_a_step_count_beyond_its_budget_before_stepping() {
    let t = times(11, 1.0);
    // 10 intervals of 0.1 with step 1e-3: exactly 1000 steps.
    assert_eq!(rk4_step_count(&t, Some(1e-3)), 1000.0);
    let mut calls = 0;
    let ok = rk4(&Osc, &t, [1.0, 0.0], Some(1e-3), 1000, &NEVER, |_, _| {
        calls += 1
    });
    assert_eq!(ok.unwrap().accepted, 1000);
    for step in [1e-4, 1e-300, f64::MIN_POSITIVE] {
        let mut calls = 0;
        let e = rk4(&Osc, &t, [1.0, 0.0], Some(step), 1000, &NEVER, |_, _| {
            calls += 1
        })
        .unwrap_err();
        assert!(e.reason.contains("max_steps = 1000"), "{e:?}");
        assert_eq!(calls, 0, "no output before the budget check");
    }
}

#[test]
fn a_raised_stop_flag_interrupts_both_integrators() {
    let stop = Stop::new();
    stop.raise();
    let t = times(3, 1.0);
    let e = rk4(&Osc, &t, [1.0, 0.0], Some(1e-6), u64::MAX, &stop, |_, _| {}).unwrap_err();
    assert_eq!(e.reason, INTERRUPTED);
    let e = dopri5(
        &Osc,
        &t,
        [1.0, 0.0],
        &Tolerances::default(),
        &stop,
        |_, _| {},
    )
    .unwrap_err();
    assert_eq!(e.reason, INTERRUPTED);
}
