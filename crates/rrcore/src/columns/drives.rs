//! The columns of the drive trains ([`DriveColumns`], docs/theory.md §15), with the
//! design-by-design validation of their values.

use super::broadcast::at;
use crate::checks::{check_len, distinct, indexed};
use crate::error::Result;
use crate::model::{Drive, Drives, DRIVE_FIELDS};

/// The two drives' parameters over a batch (docs/theory.md §15): `fields[joint][k]` is the
/// column of [`DRIVE_FIELDS`]`[k]` of drive `joint + 1`, `None` for its default
/// ([`Drive::default`]).
#[derive(Debug, Clone, Copy, Default)]
pub struct DriveColumns<'a> {
    /// The columns, by joint, then in the order of [`DRIVE_FIELDS`].
    pub fields: [[Option<&'a [f64]>; 8]; 2],
}

impl DriveColumns<'_> {
    /// The drives of design `i`.
    #[inline]
    pub fn get(&self, i: usize) -> Drives {
        let one = |j: usize| {
            let d = Drive::default();
            let f = &self.fields[j];
            let v = |k: usize, default: f64| f[k].map_or(default, |c| at(c, i));
            Drive {
                gear: v(0, d.gear),
                rotor_inertia: v(1, d.rotor_inertia),
                viscous: v(2, d.viscous),
                coulomb: v(3, d.coulomb),
                efficiency: v(4, d.efficiency),
                torque_max: v(5, d.torque_max),
                speed_max: v(6, d.speed_max),
                torque_rms_max: v(7, d.torque_rms_max),
            }
        };
        Drives {
            d1: one(0),
            d2: one(1),
        }
    }

    /// Checks lengths against `n` and every design's values (errors name e.g. `gear2`).
    pub fn validate(&self, n: usize) -> Result<()> {
        let mut all = Vec::new();
        for (j, joint) in self.fields.iter().enumerate() {
            for (k, col) in joint.iter().enumerate() {
                if let Some(col) = col {
                    check_len(&format!("{}{}", DRIVE_FIELDS[k], j + 1), col, n)?;
                }
                all.push(*col);
            }
        }
        (0..distinct(&all, n))
            .try_for_each(|i| self.get(i).validate().map_err(|e| indexed(e, i, n)))
    }
}
