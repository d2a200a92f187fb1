//! The columns of the motion laws: the paper's cycloidal law ([`CycloidalColumns`]), the
//! point-to-point moves ([`PointToPointColumns`]), the spline moves ([`SplineColumns`]), and
//! [`LawColumns`], any of them.

use super::broadcast::at;
use crate::checks::{check_len, distinct, indexed};
use crate::error::Result;
use crate::model::profile::DEFAULT_ACCEL_FRACTION;
use crate::model::spline::{check_coefficients, Spline, MAX_SPLINE_COEFFS};
use crate::model::{Cycloidal, Law, PointToPoint, Profile};

/// The cycloidal law's parameters over a batch.
#[derive(Debug, Clone, Copy)]
pub struct CycloidalColumns<'a> {
    /// Amplitude of OA.
    pub a1: &'a [f64],
    /// Amplitude of AB.
    pub a2: &'a [f64],
    /// Angular frequency.
    pub omega0: &'a [f64],
    /// Start angle of OA (default 0).
    pub phi10: Option<&'a [f64]>,
    /// Start angle of AB (default 0).
    pub phi20: Option<&'a [f64]>,
}

impl<'a> CycloidalColumns<'a> {
    /// The law from rest at `phi = 0` (no start angles).
    pub fn from_zero(a1: &'a [f64], a2: &'a [f64], omega0: &'a [f64]) -> Self {
        CycloidalColumns {
            a1,
            a2,
            omega0,
            phi10: None,
            phi20: None,
        }
    }
}

impl CycloidalColumns<'_> {
    /// The law of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Cycloidal {
        Cycloidal {
            a1: at(self.a1, i),
            a2: at(self.a2, i),
            omega0: at(self.omega0, i),
            phi10: self.phi10.map_or(0.0, |c| at(c, i)),
            phi20: self.phi20.map_or(0.0, |c| at(c, i)),
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 5] {
        [
            ("A1", Some(self.a1)),
            ("A2", Some(self.a2)),
            ("omega0", Some(self.omega0)),
            ("phi10", self.phi10),
            ("phi20", self.phi20),
        ]
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        validate_law_columns(&self.columns(), n, |i| self.get(i).validate())
    }

    /// True when the amplitudes and start angles are shared (every design moves alike).
    pub(crate) fn pose_shared(&self) -> bool {
        self.columns()
            .iter()
            .all(|(_, c)| c.is_none_or(|c| c.len() == 1))
    }
}

/// Lengths of a law's columns against `n`, then every distinct design's values.
fn validate_law_columns(
    cols: &[(&'static str, Option<&[f64]>)],
    n: usize,
    check: impl Fn(usize) -> Result<()>,
) -> Result<()> {
    for (name, col) in cols {
        if let Some(col) = col {
            check_len(name, col, n)?;
        }
    }
    let all: Vec<Option<&[f64]>> = cols.iter().map(|(_, c)| *c).collect();
    (0..distinct(&all, n)).try_for_each(|i| check(i).map_err(|e| indexed(e, i, n)))
}

/// The point-to-point law's parameters over a batch. `profile` holds the profiles' codes
/// ([`Profile::code`], a float column like every other).
#[derive(Debug, Clone, Copy)]
pub struct PointToPointColumns<'a> {
    /// Amplitude of OA.
    pub a1: &'a [f64],
    /// Amplitude of AB.
    pub a2: &'a [f64],
    /// Duration of the move.
    pub duration: &'a [f64],
    /// Codes of the profiles.
    pub profile: &'a [f64],
    /// The trapezoid's accelerating fraction (default 1/3).
    pub accel_fraction: Option<&'a [f64]>,
    /// Start angle of OA (default 0).
    pub phi10: Option<&'a [f64]>,
    /// Start angle of AB (default 0).
    pub phi20: Option<&'a [f64]>,
}

impl PointToPointColumns<'_> {
    /// The law of design `i` (an invalid profile code, refused by
    /// [`PointToPointColumns::validate`], reads as the cycloidal profile).
    #[inline(always)]
    pub fn get(&self, i: usize) -> PointToPoint {
        PointToPoint {
            a1: at(self.a1, i),
            a2: at(self.a2, i),
            duration: at(self.duration, i),
            phi10: self.phi10.map_or(0.0, |c| at(c, i)),
            phi20: self.phi20.map_or(0.0, |c| at(c, i)),
            accel_fraction: self
                .accel_fraction
                .map_or(DEFAULT_ACCEL_FRACTION, |c| at(c, i)),
            profile: Profile::from_code(at(self.profile, i)).unwrap_or(Profile::Cycloidal),
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 7] {
        [
            ("A1", Some(self.a1)),
            ("A2", Some(self.a2)),
            ("duration", Some(self.duration)),
            ("profile", Some(self.profile)),
            ("accel_fraction", self.accel_fraction),
            ("phi10", self.phi10),
            ("phi20", self.phi20),
        ]
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        validate_law_columns(&self.columns(), n, |i| {
            Profile::from_code(at(self.profile, i))?;
            self.get(i).validate()
        })
    }

    /// True when duration, profile and accelerating fraction are shared: the profile in time
    /// is then the same for every design.
    pub(crate) fn timing_shared(&self) -> bool {
        let one = |c: Option<&[f64]>| c.is_none_or(|c| c.len() == 1);
        one(Some(self.duration)) && one(Some(self.profile)) && one(self.accel_fraction)
    }

    /// True when every parameter is shared.
    pub(crate) fn all_shared(&self) -> bool {
        self.columns()
            .iter()
            .all(|(_, c)| c.is_none_or(|c| c.len() == 1))
    }
}

/// A spline move's parameters over a batch (docs/theory.md §20): amplitudes, duration and
/// start angles per design, and the two joints' B-spline coefficients shared by all designs
/// (`K + 3` each for `K` uniform intervals).
#[derive(Debug, Clone, Copy)]
pub struct SplineColumns<'a> {
    /// Amplitude of OA.
    pub a1: &'a [f64],
    /// Amplitude of AB.
    pub a2: &'a [f64],
    /// Duration of the move.
    pub duration: &'a [f64],
    /// Start angle of OA (default 0).
    pub phi10: Option<&'a [f64]>,
    /// Start angle of AB (default 0).
    pub phi20: Option<&'a [f64]>,
    /// The B-spline coefficients of OA's normalized profile.
    pub coef1: &'a [f64],
    /// The B-spline coefficients of AB's normalized profile.
    pub coef2: &'a [f64],
}

impl SplineColumns<'_> {
    /// The law of design `i` (coefficients beyond [`MAX_SPLINE_COEFFS`] or counts that
    /// differ, refused by [`SplineColumns::validate`], are cut to what fits).
    #[inline(always)]
    pub fn get(&self, i: usize) -> Spline {
        let mut coef = [[0.0; MAX_SPLINE_COEFFS]; 2];
        let n = self
            .coef1
            .len()
            .min(self.coef2.len())
            .min(MAX_SPLINE_COEFFS);
        coef[0][..n].copy_from_slice(&self.coef1[..n]);
        coef[1][..n].copy_from_slice(&self.coef2[..n]);
        Spline {
            a1: at(self.a1, i),
            a2: at(self.a2, i),
            duration: at(self.duration, i),
            phi10: self.phi10.map_or(0.0, |c| at(c, i)),
            phi20: self.phi20.map_or(0.0, |c| at(c, i)),
            knots: n.max(3) - 3,
            coef,
        }
    }

    fn columns(&self) -> [(&'static str, Option<&[f64]>); 5] {
        [
            ("A1", Some(self.a1)),
            ("A2", Some(self.a2)),
            ("duration", Some(self.duration)),
            ("phi10", self.phi10),
            ("phi20", self.phi20),
        ]
    }

    /// Checks the coefficients (their counts, values and end conditions), then lengths
    /// against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        Spline::new([0.0; 2], 1.0, [0.0; 2], [self.coef1, self.coef2])?;
        check_coefficients("coef1", self.coef1)?;
        validate_law_columns(&self.columns(), n, |i| self.get(i).validate())
    }

    /// True when every parameter is shared.
    pub(crate) fn all_shared(&self) -> bool {
        self.columns()
            .iter()
            .all(|(_, c)| c.is_none_or(|c| c.len() == 1))
    }
}

/// A motion law over a batch: the cycloidal law, a point-to-point move or a spline move.
#[derive(Debug, Clone, Copy)]
pub enum LawColumns<'a> {
    /// The paper's law.
    Cycloidal(CycloidalColumns<'a>),
    /// A point-to-point move.
    PointToPoint(PointToPointColumns<'a>),
    /// A spline move.
    Spline(SplineColumns<'a>),
}

impl<'a> From<CycloidalColumns<'a>> for LawColumns<'a> {
    fn from(l: CycloidalColumns<'a>) -> Self {
        LawColumns::Cycloidal(l)
    }
}

impl<'a> From<PointToPointColumns<'a>> for LawColumns<'a> {
    fn from(l: PointToPointColumns<'a>) -> Self {
        LawColumns::PointToPoint(l)
    }
}

impl LawColumns<'_> {
    /// The law of design `i`.
    #[inline(always)]
    pub fn get(&self, i: usize) -> Law {
        match self {
            LawColumns::Cycloidal(l) => Law::Cycloidal(l.get(i)),
            LawColumns::PointToPoint(l) => Law::PointToPoint(l.get(i)),
            LawColumns::Spline(l) => Law::Spline(l.get(i)),
        }
    }

    /// Checks lengths against `n` and every design's values.
    pub fn validate(&self, n: usize) -> Result<()> {
        match self {
            LawColumns::Cycloidal(l) => l.validate(n),
            LawColumns::PointToPoint(l) => l.validate(n),
            LawColumns::Spline(l) => l.validate(n),
        }
    }
}
