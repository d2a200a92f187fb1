//! The outputs of the derivative pass: every output a sample can have, in the order of its
//! value array, and which of them a call writes per direction.

/// Every output a sample can have, in the order of its value array: the joint torques, the
/// loads, the motor-side torques.
pub const ALL_OUTPUTS: [&str; 8] = ["M1", "M2", "Fx", "Fy", "Mz", "M0", "tau1", "tau2"];

/// The outputs written per direction: indices into [`ALL_OUTPUTS`] (the torques, then the
/// loads with `with_loads`, then `tau1 tau2` with drives).
pub fn output_slots(with_loads: bool, with_drives: bool) -> &'static [usize] {
    match (with_loads, with_drives) {
        (false, false) => &[0, 1],
        (true, false) => &[0, 1, 2, 3, 4, 5],
        (false, true) => &[0, 1, 6, 7],
        (true, true) => &[0, 1, 2, 3, 4, 5, 6, 7],
    }
}

/// The names of [`output_slots`], in order.
pub fn output_names(with_loads: bool, with_drives: bool) -> Vec<&'static str> {
    output_slots(with_loads, with_drives)
        .iter()
        .map(|&i| ALL_OUTPUTS[i])
        .collect()
}

/// Names of the derivative outputs per direction: the torques, then the loads when asked.
pub const DERIVATIVE_NAMES: [&str; 6] = ["M1", "M2", "Fx", "Fy", "Mz", "M0"];

/// The length of a sample's value array (`Job::sample` in [`super`]): [`ALL_OUTPUTS`], then the
/// joint rates `dphi1 dphi2`.
pub(crate) const SAMPLE_LEN: usize = 10;
