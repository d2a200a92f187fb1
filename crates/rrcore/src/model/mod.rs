//! The model of one design: the arm ([`arm`]), the platform ([`platform`]), the joints' state
//! ([`state`]) and motion laws ([`motion`], [`profile`], [`spline`]). Plain parameters with
//! their validation and derived coefficients; no batching, no algorithms.

pub mod arm;
pub mod drive;
pub mod drive_terms;
pub mod motion;
pub mod platform;
pub mod profile;
pub mod spline;
pub mod state;

pub use arm::{default_centre, default_inertia, Arm, ArmParams, Coeffs};
pub use drive::{Drive, Drives, DRIVE_FIELDS};
pub use drive_terms::{DriveTerms, DrivesTerms, RotorForces};
pub use motion::{Cycloidal, CycloidalParams, Law, PointToPoint, Profile, Spline};
pub use platform::{
    platform_state, Platform, PlatformState, Spin, StationField, EARTH_RADIUS, MU_EARTH,
};
pub use state::State;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn homogeneous_coefficients_match_the_paper() {
        // Eqs. (7)-(9): A11 = (m1/3 + m2) l1^2, A22 = m2 l2^2/3, A12 = m2 l1 l2/2.
        let arm = Arm::homogeneous(1.3, 0.7, 2.0, 0.5);
        let k = arm.coeffs();
        assert!((k.a11 - (2.0 / 3.0 + 0.5) * 1.3 * 1.3).abs() < 1e-15);
        assert!((k.a22 - 0.5 * 0.7 * 0.7 / 3.0).abs() < 1e-15);
        assert!((k.a12 - 0.5 * 1.3 * 0.7 / 2.0).abs() < 1e-15);
        assert!((k.k1 - (1.0 + 0.5) * 1.3).abs() < 1e-15);
        assert!((k.k2 - 0.5 * 0.35).abs() < 1e-15);
    }

    #[test]
    fn validation_names_the_parameter() {
        let mut arm = Arm::homogeneous(1.0, 1.0, 1.0, 1.0);
        arm.m2 = -1.0;
        let e = arm.validate().unwrap_err();
        assert!(e.to_string().starts_with("m2 = -1"), "{e}");
        arm.m2 = 1.0;
        arm.c1 = 1.5;
        assert!(arm
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("c1 = 1.5"));
        let p = Platform {
            radius: f64::NAN,
            ..Platform::default()
        };
        assert!(p
            .validate()
            .unwrap_err()
            .to_string()
            .starts_with("radius = NaN"));
    }
}
