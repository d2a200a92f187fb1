//! Tests of the batches: against single samples, thread-count independence, validation and
//! errors, cancellation, the central field's reach, the terms, both frames, the shared-motion
//! cache (the loads' in `load_tests.rs`).

use super::*;
use crate::algorithm::inverse::Trig;
use crate::error::{Error, Stop};
use crate::lanes::W;

use crate::algorithm::inverse::inertial;

pub(super) struct Owned {
    l1: Vec<f64>,
    m2: Vec<f64>,
    omega: Vec<f64>,
    a2: Vec<f64>,
    pub(super) t: Vec<f64>,
}

pub(super) fn owned(n: usize, nt: usize) -> Owned {
    Owned {
        l1: (0..n).map(|i| 0.5 + 0.01 * i as f64).collect(),
        m2: (0..n).map(|i| 1.0 + 0.003 * i as f64).collect(),
        omega: (0..n).map(|i| -2.0 + 0.004 * i as f64).collect(),
        a2: vec![2.0],
        t: (0..nt).map(|j| j as f64 / (nt - 1) as f64).collect(),
    }
}

pub(super) fn batch(o: &Owned) -> Batch<'_> {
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
            motion: MotionColumns::Cycloidal(CycloidalColumns::from_zero(
                &[1.0],
                &o.a2,
                &[std::f64::consts::TAU],
            )),
            t: &o.t,
        },
    }
}

/// The torques M1, M2 of every design of `b`, or the batch's error.
fn try_run(b: &Batch<'_>, frame: Frame) -> std::result::Result<(Vec<f64>, Vec<f64>), Error> {
    let len = b.motion.samples();
    let (mut m1, mut m2) = (vec![0.0; len], vec![0.0; len]);
    let out = InverseOut {
        m1: &mut m1,
        m2: &mut m2,
        terms: None,
    };
    inverse_dynamics(b, frame, out).map(|()| (m1, m2))
}

fn run(b: &Batch<'_>, frame: Frame) -> (Vec<f64>, Vec<f64>) {
    try_run(b, frame).unwrap()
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
            omega0: &[1.0],
            phi10: None,
            phi20: None,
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
        central_mu: Some(&[1.0]),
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
fn frames_agree_with_central_field_spin_up_and_payload() {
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
        central_mu: Some(&mus),
        inertia: None,
    };
    let (i1, i2) = run(&b, Frame::Inertial);
    let (p1, p2) = run(&b, Frame::Platform);
    let scale = i1.iter().chain(&i2).fold(1.0f64, |a, v| a.max(v.abs()));
    for k in 0..i1.len() {
        assert!((i1[k] - p1[k]).abs() < 1e-13 * scale, "{} {}", i1[k], p1[k]);
        assert!((i2[k] - p2[k]).abs() < 1e-13 * scale, "{} {}", i2[k], p2[k]);
    }
    // The gradient changes the torques (by a tiny amount at this size).
    b.platform.central_mu = None;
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
    // only the law's clock (sin, cos of omega0 t).
    for a2 in [vec![2.0], (0..13).map(|i| 0.5 + 0.2 * i as f64).collect()] {
        shared_case(a2);
    }
}

/// Checks that design `i` of `b` (made by [`batch`] from `o`) run alone, its law's columns
/// narrowed to `motion` (so that nothing is shared), gives the bits of its row of the
/// batch's torques `m`.
fn assert_alone_gives_its_row<'a>(
    o: &'a Owned,
    b: &Batch<'a>,
    i: usize,
    motion: MotionColumns<'a>,
    frame: Frame,
    (m1, m2): (&[f64], &[f64]),
    what: &str,
) {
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
            motion,
            ..b.motion
        },
    };
    assert!(one.motion.shared().is_none());
    let (s1, s2) = run(&one, frame);
    let row = i * o.t.len()..(i + 1) * o.t.len();
    assert_eq!(&m1[row.clone()], &s1[..], "{what}");
    assert_eq!(&m2[row], &s2[..], "{what}");
}

fn shared_case(a2: Vec<f64>) {
    let mut o = owned(13, 333);
    o.a2 = a2;
    let b = batch(&o);
    assert!(b.motion.shared().is_some());
    for frame in [Frame::Inertial, Frame::Platform] {
        let (m1, m2) = run(&b, frame);
        for i in [0, 5, 12] {
            let motion = match b.motion.motion {
                MotionColumns::Cycloidal(law) if law.a2.len() > 1 => {
                    MotionColumns::Cycloidal(CycloidalColumns {
                        a2: &o.a2[i..i + 1],
                        ..law
                    })
                }
                other => other,
            };
            assert_alone_gives_its_row(&o, &b, i, motion, frame, (&m1, &m2), "");
        }
    }
}

#[test]
fn point_to_point_cache_gives_the_same_bits() {
    // One timing (duration, profile, fraction) for all: with amplitudes and start angles per
    // design only the profile in time is shared, with everything shared the whole motion.
    // The times run past both ends of the move (the hold), odd sizes off the lane blocks.
    use crate::batch::motion::shared::SharedMotion;
    use crate::columns::PointToPointColumns;
    use crate::model::Profile;
    let mut o = owned(11, 301);
    o.t = (0..301).map(|j| -0.2 + 1.5 * j as f64 / 300.0).collect();
    let a1: Vec<f64> = (0..11).map(|i| -1.0 + 0.3 * i as f64).collect();
    let phi20: Vec<f64> = (0..11).map(|i| 0.1 * i as f64).collect();
    for profile in Profile::ALL {
        let code = [profile.code()];
        for per_design in [false, true] {
            let law = PointToPointColumns {
                a1: if per_design { &a1 } else { &[0.7] },
                a2: &[-1.2],
                duration: &[0.9],
                profile: &code,
                accel_fraction: Some(&[0.3]),
                phi10: Some(&[0.25]),
                phi20: per_design.then_some(&phi20[..]),
            };
            let b = Batch {
                motion: MotionBatch {
                    motion: MotionColumns::PointToPoint(law),
                    ..batch(&o).motion
                },
                ..batch(&o)
            };
            let shared = b.motion.shared();
            assert!(match &shared {
                Some(SharedMotion::Profile(_)) => per_design,
                Some(SharedMotion::Full(_)) => !per_design,
                _ => false,
            });
            let (m1, m2) = run(&b, Frame::Inertial);
            for i in [0, 4, 10] {
                let pick = |c: &'static [f64], v: &[f64]| {
                    if v.len() > 1 {
                        vec![v[i]]
                    } else {
                        c.to_vec()
                    }
                };
                let (oa1, op2) = (
                    pick(&[0.7], law.a1),
                    pick(&[0.0], law.phi20.unwrap_or(&[0.0])),
                );
                let one_law = PointToPointColumns {
                    a1: &oa1,
                    phi20: Some(&op2),
                    ..law
                };
                let motion = MotionColumns::PointToPoint(one_law);
                let what = format!("{profile:?} {per_design}");
                assert_alone_gives_its_row(&o, &b, i, motion, Frame::Inertial, (&m1, &m2), &what);
            }
        }
    }
}

/// `inverse_one_checked` against the general entry on one design: the same bits, and on a
/// non-finite torque, bad times or an arm reaching the centre the same error.
#[test]
fn the_one_design_entry_is_the_general_path() {
    let general = |b: &Batch<'_>| try_run(b, Frame::Inertial);
    let one = |b: &Batch<'_>| {
        let len = b.motion.t.len();
        let (mut m1, mut m2) = (vec![0.0; len], vec![0.0; len]);
        inverse_one_checked(b, &mut m1, &mut m2).map(|()| (m1, m2))
    };
    for (omega, nt) in [(0.3, 1), (-2.0, 7), (1e200, 5), (5.0, CHUNK)] {
        let mut o = owned(1, nt.max(2));
        o.omega[0] = omega;
        o.t.truncate(nt);
        if nt == 1 {
            o.t[0] = 0.37;
        }
        let b = batch(&o);
        let (g, h) = (general(&b), one(&b));
        match (&g, &h) {
            (Ok((g1, g2)), Ok((h1, h2))) => {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!((bits(g1), bits(g2)), (bits(h1), bits(h2)), "omega {omega}");
            }
            // Debug text: the value in a non-finite error may be NaN (never equal to itself).
            _ => assert_eq!(format!("{g:?}"), format!("{h:?}"), "omega {omega}"),
        }
        assert_eq!(g.is_err(), omega == 1e200);
    }
    // Times out of order, and a central field the arm reaches: the general path's errors.
    let mut o = owned(1, 4);
    o.t.swap(1, 2);
    let b = batch(&o);
    assert_eq!(one(&b).unwrap_err(), general(&b).unwrap_err());
    let o = owned(1, 4);
    let mut b = batch(&o);
    b.platform = PlatformColumns {
        radius: &[1.0],
        central_mu: Some(&[1.0]),
        ..b.platform
    };
    assert!(matches!(one(&b).unwrap_err(), Error::Parameter { .. }));
    assert_eq!(one(&b).unwrap_err(), general(&b).unwrap_err());
    // Not one design, or more than one chunk: refused, not computed.
    let o = owned(2, 4);
    assert!(matches!(one(&batch(&o)).unwrap_err(), Error::Shape { .. }));
    let o = owned(1, CHUNK + 1);
    assert!(matches!(one(&batch(&o)).unwrap_err(), Error::Shape { .. }));
}

/// The small call's kernel computes its tail in narrower blocks than the general one: at every
/// length of tail (1 to 2W + 3 samples, uneven times), with a spin-up and with a central field
/// the arm does not reach, every sample has the general path's bits.
#[test]
fn the_one_design_entry_has_the_general_bits_at_every_tail() {
    let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
    for variant in ["plain", "spin", "central"] {
        for nt in 1..=2 * W + 3 {
            let mut o = owned(1, nt.max(2));
            o.t = (0..nt)
                .map(|j| 0.11 + 0.37 * j as f64 + 0.01 * (j * j) as f64)
                .collect();
            let mut b = batch(&o);
            match variant {
                "spin" => b.platform.spin_duration = Some(&[1.7]),
                "central" => {
                    b.platform.radius = &[40.0];
                    b.platform.central_mu = Some(&[3.0e3]);
                }
                _ => {}
            }
            let (g1, g2) = try_run(&b, Frame::Inertial).unwrap();
            let (mut h1, mut h2) = (vec![0.0; nt], vec![0.0; nt]);
            inverse_one_checked(&b, &mut h1, &mut h2).unwrap();
            assert_eq!(
                (bits(&g1), bits(&g2)),
                (bits(&h1), bits(&h2)),
                "{variant} {nt}"
            );
            assert!(g1.iter().chain(&g2).all(|v| v.is_finite() && *v != 0.0));
        }
    }
}
