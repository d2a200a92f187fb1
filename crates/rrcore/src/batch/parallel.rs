//! Running a batch in parallel: fixed chunks of the flat sample index over rayon's pool, a
//! scan of every output for non-finite values, and the words an error uses to describe the
//! design that produced one.

use crate::error::{try_vec, Error, Result, Stop};
use crate::lanes::scan::first_nonfinite;
use crate::model::{Arm, Platform};
use rayon::prelude::*;

/// Samples per parallel task: large enough to amortize scheduling, small enough to balance two
/// cores on a single long trajectory and to stay in cache.
pub const CHUNK: usize = 4096;

/// Where the first non-finite output value is: flat sample index, output buffer, value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct NonFiniteAt {
    pub index: usize,
    pub buf: usize,
    pub value: f64,
}

/// Refuses an output buffer `name` whose length is not `len`.
pub(crate) fn check_out(name: &str, buf: &[f64], len: usize) -> Result<()> {
    check_count(name, buf.len(), len)
}

/// Refuses `got` things named `name` where `expected` are needed (buffers, values).
pub(crate) fn check_count(name: &str, got: usize, expected: usize) -> Result<()> {
    if got == expected {
        Ok(())
    } else {
        Err(Error::Shape {
            name: name.to_string(),
            got,
            expected: expected.to_string(),
        })
    }
}

/// Splits every buffer into consecutive chunks of [`CHUNK`] values and runs `f(start, chunk)`
/// on the chunks in parallel (see [`for_each_chunk_of`]).
pub(crate) fn for_each_chunk<F>(
    bufs: Vec<&mut [f64]>,
    scan: usize,
    stop: &Stop,
    f: F,
) -> Result<Option<NonFiniteAt>>
where
    F: Fn(usize, &mut [&mut [f64]]) + Sync + Send,
{
    for_each_chunk_of(CHUNK, bufs, scan, stop, f)
}

/// [`for_each_chunk`] with chunks of `chunk` values. Each chunk first polls `stop` (a raised
/// flag skips the remaining chunks and returns [`Error::Cancelled`]), and after `f` scans its
/// first `scan` buffers for non-finite values; the lowest such sample is returned.
pub(crate) fn for_each_chunk_of<F>(
    chunk: usize,
    bufs: Vec<&mut [f64]>,
    scan: usize,
    stop: &Stop,
    f: F,
) -> Result<Option<NonFiniteAt>>
where
    F: Fn(usize, &mut [&mut [f64]]) + Sync + Send,
{
    let len = bufs.first().map_or(0, |b| b.len());
    let count = len.div_ceil(chunk);
    let mut chunks: Vec<Vec<&mut [f64]>> = try_vec(count, "the chunk table")?;
    for _ in 0..count {
        chunks.push(try_vec(bufs.len(), "the chunk table")?);
    }
    for buf in bufs {
        for (k, c) in buf.chunks_mut(chunk).enumerate() {
            chunks[k].push(c);
        }
    }
    let first = std::sync::Mutex::new(None::<NonFiniteAt>);
    let each = |(k, mut c): (usize, Vec<&mut [f64]>)| {
        if stop.raised() {
            return;
        }
        f(k * chunk, &mut c);
        for (i, buf) in c.iter().take(scan).enumerate() {
            if let Some(j) = first_nonfinite(buf) {
                let at = NonFiniteAt {
                    index: k * chunk + j,
                    buf: i,
                    value: buf[j],
                };
                // Rare (an error follows), so a lock is fine; keep the lowest sample.
                let mut g = first.lock().unwrap_or_else(|e| e.into_inner());
                if g.is_none_or(|g| (at.index, at.buf) < (g.index, g.buf)) {
                    *g = Some(at);
                }
            }
        }
    };
    // One chunk runs on the calling thread: handing it to the pool and waiting for it costs
    // 10-30 us, more than a small call's work. The chunks are the same either way, so the
    // results do not depend on it (nor on the number of threads).
    if chunks.len() <= 1 {
        chunks.into_iter().enumerate().for_each(each);
    } else {
        chunks.into_par_iter().enumerate().for_each(each);
    }
    stop.check()?;
    Ok(first.into_inner().unwrap_or_else(|e| e.into_inner()))
}

/// Words on which inputs of a design are extreme, for an error on a non-finite result:
/// magnitudes of at least 1e15 or (non-zero) at most 1e-15, and an arm long enough to reach
/// the centre of a central field. Lists the largest inputs when none is extreme.
pub(crate) fn extreme_hint(
    params: &[(&str, f64)],
    arm: Option<&Arm>,
    p: Option<&Platform>,
) -> String {
    let mut notes: Vec<String> = params
        .iter()
        .filter(|(_, v)| v.abs() >= 1e15 || (*v != 0.0 && v.abs() <= 1e-15))
        .map(|(k, v)| format!("{k} = {v:e}"))
        .collect();
    if let (Some(a), Some(p)) = (arm, p) {
        let reach = a.l1 + a.l2;
        if p.central_mu > 0.0 && reach >= p.radius {
            notes.push(format!(
                "the arm (l1 + l2 = {reach:e}) can reach the centre of the central field \
                 (radius = {:e})",
                p.radius
            ));
        }
    }
    if !notes.is_empty() {
        return format!(
            "extreme inputs of this design (the arithmetic overflows): {}",
            notes.join(", ")
        );
    }
    let mut big: Vec<&(&str, f64)> = params.iter().collect();
    big.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
    let top: Vec<String> = big
        .iter()
        .take(3)
        .map(|(k, v)| format!("{k} = {v:e}"))
        .collect();
    format!(
        "no input of this design is extreme; its largest are {}",
        top.join(", ")
    )
}

/// An arm's and a platform's parameters by their public names.
pub(crate) fn design_params(a: &Arm, p: &Platform) -> Vec<(&'static str, f64)> {
    vec![
        ("l1", a.l1),
        ("l2", a.l2),
        ("m1", a.m1),
        ("m2", a.m2),
        ("c1", a.c1),
        ("c2", a.c2),
        ("J1", a.j1),
        ("J2", a.j2),
        ("payload", a.payload),
        ("omega", p.omega),
        ("omega_dot", p.omega_dot),
        ("radius", p.radius),
        ("gravity_x", p.gx),
        ("gravity_y", p.gy),
        ("spin_duration", p.spin_duration),
        ("central_mu", p.central_mu),
        ("inertia", p.inertia),
    ]
}
