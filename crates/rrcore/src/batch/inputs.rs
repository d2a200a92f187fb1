//! A batch's inputs: the designs (arm and platform columns) with their motion, the one
//! validation of them all, and the words an error uses for one design's sample.

use super::motion::MotionBatch;
use super::parallel::{design_params, extreme_hint, NonFiniteAt};
use crate::columns::{check_reach, ArmColumns, PlatformColumns};
use crate::error::{Error, Result};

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
