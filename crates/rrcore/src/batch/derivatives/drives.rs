//! The drive trains in the derivative pass (docs/theory.md §18.2): the rotors' torques and the
//! motor-side torques on dual numbers, by the drives' one generic arithmetic
//! ([`crate::model::DrivesTerms`]), seeded by the drive parameters asked for.

use super::outputs::SAMPLE_LEN;
use super::params::Param;
use crate::columns::DriveColumns;
use crate::error::{Error, Result};
use crate::lanes::dual::Dual;
use crate::model::{DriveTerms, Drives, DrivesTerms, State};

/// The drive parameters with a derivative, by joint then field (gear, rotor inertia, viscous,
/// Coulomb friction, efficiency).
const DRIVE_PARAMS: [[Param; 5]; 2] = [
    [
        Param::Gear1,
        Param::RotorInertia1,
        Param::Viscous1,
        Param::Coulomb1,
        Param::Efficiency1,
    ],
    [
        Param::Gear2,
        Param::RotorInertia2,
        Param::Viscous2,
        Param::Coulomb2,
        Param::Efficiency2,
    ],
];

/// Whether `p` is a drive parameter.
pub fn is_drive_param(p: Param) -> bool {
    DRIVE_PARAMS.iter().flatten().any(|q| *q == p)
}

/// Refuses a drive parameter when the batch has no drives.
pub fn check_drive_params(wrt: &[Param], drives: Option<&DriveColumns<'_>>) -> Result<()> {
    match wrt.iter().find(|p| is_drive_param(**p)) {
        Some(p) if drives.is_none() => Err(Error::parameter(
            p.name(),
            f64::NAN,
            "is a drive train's parameter: the arm has no drives",
        )),
        _ => Ok(()),
    }
}

/// Design `b`'s drives as duals, each parameter seeded by `seed` (value, parameter).
pub fn seeded<const K: usize>(
    d: &Drives,
    seed: &impl Fn(f64, Param) -> Dual<K>,
) -> DrivesTerms<Dual<K>> {
    let one = |t: DriveTerms<f64>, ps: &[Param; 5]| DriveTerms {
        gear: seed(t.gear, ps[0]),
        rotor_inertia: seed(t.rotor_inertia, ps[1]),
        viscous: seed(t.viscous, ps[2]),
        coulomb: seed(t.coulomb, ps[3]),
        efficiency: seed(t.efficiency, ps[4]),
    };
    DrivesTerms {
        d1: one(d.d1.terms(), &DRIVE_PARAMS[0]),
        d2: one(d.d2.terms(), &DRIVE_PARAMS[1]),
    }
}

/// Adds the rotors to a sample's outputs `vals` ([`ALL_OUTPUTS`]: the arm's `M1 M2` and, with
/// `with_loads`, its loads) and writes `tau1 tau2`, as `batch::drives::apply_drives` does for
/// the values: the rotors' joint torques, their spin momentum's rate in `Mz` and `M0`
/// (docs/theory.md §15.8), then the motor-side torques of the joint torques.
pub fn add_drives<const K: usize>(
    d: &DrivesTerms<Dual<K>>,
    x: &State<Dual<K>>,
    wd: Dual<K>,
    with_loads: bool,
    vals: &mut [Dual<K>; SAMPLE_LEN],
) {
    let f = d.forces(x.ddphi1, x.ddphi2, wd).joint_torques();
    vals[0] = vals[0] + (f.relative[0] + f.euler[0]);
    vals[1] = vals[1] + (f.relative[1] + f.euler[1]);
    if with_loads {
        let [rel, eul] = d.spin_rates(x.ddphi1, x.ddphi2, wd);
        vals[4] = vals[4] - (rel + eul);
        vals[5] = vals[5] + (rel + eul);
    }
    let w = d.rotor_speeds(x.dphi1, x.dphi2);
    let tau = d.motor_torques(vals[0], vals[1], w);
    vals[6] = tau[0];
    vals[7] = tau[1];
}
