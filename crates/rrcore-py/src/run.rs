//! Running the core from Python: thread pools, the GIL released while the work runs with
//! Ctrl-C polled, panics caught as InternalError, and numpy-allocated output arrays.

use crate::errors::{param_err, rr_err, to_py, Class};
use numpy::{PyArray1, PyArrayMethods, PyReadwriteArray1};
use pyo3::exceptions::PyMemoryError;
use pyo3::prelude::*;
use rrcore::error::Stop;
use std::cell::{Cell, RefCell};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError};
use std::sync::{Arc, Mutex, OnceLock};
use std::time::{Duration, Instant};

/// Thread pools kept alive for reuse (least recently used dropped first).
const POOLS_KEPT: usize = 4;

/// Threads the kept pools may hold together (beyond the most recent pool).
const THREADS_KEPT: usize = 64;

/// How often a running computation re-attaches to check for Ctrl-C.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The message of a caught panic.
pub fn panic_message(p: &(dyn std::any::Any + Send)) -> String {
    p.downcast_ref::<&str>()
        .map(|s| s.to_string())
        .or_else(|| p.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic".into())
}

pub fn internal(py: Python<'_>, p: &(dyn std::any::Any + Send)) -> PyErr {
    rr_err(
        py,
        Class::Internal,
        format!(
            "internal error in rrplane's core (a bug; please report it with the call that \
             caused it): {}",
            panic_message(p)
        ),
    )
}

/// Runs a binding entry with a last net for panics: a panic becomes rrplane's InternalError
/// instead of pyo3's PanicException (a BaseException that `except Exception` misses). Not
/// the fix for any input: the entries return errors; this only keeps a bug from escaping.
pub fn guarded<T>(py: Python<'_>, f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r,
        Err(p) => Err(internal(py, &*p)),
    }
}

/// A rayon pool of `k` threads (1 ..= MAX_THREADS). The last [`POOLS_KEPT`] sizes used are
/// kept, fewer when they would hold more than [`THREADS_KEPT`] threads (building one per call
/// cost 0.25-4 ms, more than a small call's work); an older one is dropped, and its threads
/// exit once its last user is done.
pub fn pool(py: Python<'_>, k: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    /// The cached pools by size, least recently used first.
    type Pools = Vec<(usize, Arc<rayon::ThreadPool>)>;
    static POOLS: OnceLock<Mutex<Pools>> = OnceLock::new();
    let mut pools = POOLS
        .get_or_init(Default::default)
        .lock()
        .unwrap_or_else(|e| e.into_inner());
    if let Some(i) = pools.iter().position(|(size, _)| *size == k) {
        let entry = pools.remove(i);
        let p = entry.1.clone();
        pools.push(entry);
        return Ok(p);
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(k)
            .build()
            .map_err(|e| {
                param_err(
                    py,
                    "threads",
                    None,
                    format!("threads = {k}: the system cannot start that many threads ({e})"),
                )
            })?,
    );
    pools.push((k, p.clone()));
    // Bounded both in pools and in idle threads: forty distinct sizes in a loop must not leave
    // hundreds of threads behind. The pool just built always stays.
    let threads = |pools: &Pools| pools.iter().map(|(size, _)| size).sum::<usize>();
    while pools.len() > POOLS_KEPT || (pools.len() > 1 && threads(&pools) > THREADS_KEPT) {
        pools.remove(0);
    }
    Ok(p)
}

/// Runs of this module in progress with the GIL released, in any thread ([`run`],
/// [`run_here`]: the only code of ours that writes arrays without the GIL).
static DETACHED: AtomicUsize = AtomicUsize::new(0);

/// How many runs of this module are in progress with the GIL released. Zero, read with the
/// GIL held, stays zero until this thread releases the GIL: no array is then being written
/// by this module, and a small call may read its times without rust-numpy's borrow tracking.
pub fn detached_runs() -> usize {
    DETACHED.load(Ordering::SeqCst)
}

/// Counts a detached run in [`DETACHED`] for its lifetime (a panic included).
struct Detached;

impl Detached {
    fn new() -> Self {
        DETACHED.fetch_add(1, Ordering::SeqCst);
        Detached
    }
}

impl Drop for Detached {
    fn drop(&mut self) {
        DETACHED.fetch_sub(1, Ordering::SeqCst);
    }
}

/// Runs `f` with the GIL released, on a pool of `threads` threads when given (else rayon's
/// global pool, sized by RAYON_NUM_THREADS or the core count), mapping errors.
///
/// The work runs as a task of the pool while this thread waits for it, re-attaching every
/// [`SIGNAL_POLL`] to run Python's signal handlers: when one raises (Ctrl-C), the [`Stop`]
/// flag the core polls between chunks is raised, the work ends within milliseconds and the
/// handler's exception (KeyboardInterrupt) is returned. A panic in the core becomes
/// InternalError.
pub fn run<T: Send>(
    py: Python<'_>,
    threads: Option<usize>,
    f: impl FnOnce(&Stop) -> rrcore::Result<T> + Send,
) -> PyResult<T> {
    let pool = threads.map(|k| pool(py, k)).transpose()?;
    let stop = Stop::new();
    let mut pending: Option<PyErr> = None;
    let _counted = Detached::new();
    let outcome = py.detach(|| match &pool {
        Some(p) => p.in_place_scope(|s| wait_for(s, f, &stop, &mut pending)),
        None => rayon::in_place_scope(|s| wait_for(s, f, &stop, &mut pending)),
    });
    if let Some(e) = pending {
        return Err(e);
    }
    match outcome {
        Some(Ok(r)) => r.map_err(|e| to_py(py, e)),
        Some(Err(p)) => Err(internal(py, &*p)),
        None => Err(rr_err(
            py,
            Class::Internal,
            "internal error: the core's task ended without a result",
        )),
    }
}

/// Work (samples, or steps times trajectories) at or below which [`run_sized`] runs on the
/// calling thread with the GIL held: one chunk of the core's batches
/// (`rrcore::batch::CHUNK` samples), which the pool would run on one thread anyway. Measured:
/// handing such a job to the pool and waiting for it costs 10-30 us (far more on a busy
/// machine), the job itself 5-60 us; it finishes well before a Ctrl-C poll would fire.
pub const INLINE_WORK: usize = rrcore::batch::CHUNK;

/// [`run`] for a job of `work` units: at or below [`INLINE_WORK`] it runs inline on this thread
/// (no pool, no hand-off, GIL held; the core splits it the same way, so the results are the
/// same bits as on any number of threads); above, exactly [`run`].
pub fn run_sized<T: Send>(
    py: Python<'_>,
    work: usize,
    threads: Option<usize>,
    f: impl FnOnce(&Stop) -> rrcore::Result<T> + Send,
) -> PyResult<T> {
    if work > INLINE_WORK {
        return run(py, threads, f);
    }
    match catch_unwind(AssertUnwindSafe(|| f(&rrcore::error::NEVER))) {
        Ok(r) => r.map_err(|e| to_py(py, e)),
        Err(p) => Err(internal(py, &*p)),
    }
}

thread_local! {
    /// While a [`run_here`] computes on this thread: when Python's signals were last checked.
    static HERE: Cell<Option<Instant>> = const { Cell::new(None) };
    /// The exception a signal handler raised during this thread's [`run_here`] (Ctrl-C's
    /// KeyboardInterrupt), kept until the run returns.
    static INTERRUPT: RefCell<Option<PyErr>> = const { RefCell::new(None) };
}

/// The poll function of [`run_here`]'s [`Stop`]: on the thread of a `run_here` (elsewhere,
/// a pool's worker say, nothing to do) and at most every [`SIGNAL_POLL`], attaches to the
/// interpreter and runs Python's signal handlers; true once one raised (its exception kept in
/// [`INTERRUPT`]). The core reads the flag every few hundred steps of an integrator and
/// between chunks, so the check itself is a clock read.
fn poll_here() -> bool {
    let Some(last) = HERE.get() else {
        return false;
    };
    if last.elapsed() < SIGNAL_POLL {
        return false;
    }
    // No borrow is held across the handlers: they may run Python code, even another run_here.
    match Python::attach(|py| py.check_signals()) {
        Ok(()) => {
            HERE.set(Some(Instant::now()));
            false
        }
        Err(e) => {
            INTERRUPT.with(|i| {
                i.borrow_mut().get_or_insert(e);
            });
            true
        }
    }
}

/// Runs `f` on this thread with the GIL released (other Python threads run meanwhile), without
/// a pool: for a job that is one piece (one trajectory), which a pool would only hand to one
/// of its threads, at a hand-off of 10-30 us (far more on a busy machine) and 100-200 us in
/// the peers' one-trajectory benchmark. Ctrl-C is answered as under [`run`]: the computation
/// itself polls Python's signals every [`SIGNAL_POLL`] through its [`Stop`] (the core reads
/// it every few hundred integration steps), stops with the handler's exception
/// (KeyboardInterrupt), and the step budget is the core's as ever. A panic in the core becomes
/// InternalError.
pub fn run_here<T: Send>(
    py: Python<'_>,
    f: impl FnOnce(&Stop) -> rrcore::Result<T> + Send,
) -> PyResult<T> {
    let stop = Stop::polling(poll_here);
    let _counted = Detached::new();
    let (outcome, interrupt) = py.detach(|| {
        // Nested runs (a signal handler's own call) keep and restore the outer run's state.
        let outer = HERE.replace(Some(Instant::now()));
        let outer_interrupt = INTERRUPT.with(|i| i.borrow_mut().take());
        let outcome = catch_unwind(AssertUnwindSafe(|| f(&stop)));
        HERE.set(outer);
        let interrupt =
            INTERRUPT.with(|i| std::mem::replace(&mut *i.borrow_mut(), outer_interrupt));
        (outcome, interrupt)
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    match outcome {
        Ok(r) => r.map_err(|e| to_py(py, e)),
        Err(p) => Err(internal(py, &*p)),
    }
}

/// What a task of [`run`] returned (or its panic); `None` if it ended without a result.
type Outcome<T> = Option<std::thread::Result<rrcore::Result<T>>>;

/// Spawns `f` into the scope's pool and waits for its result, running Python's signal handlers
/// every [`SIGNAL_POLL`]; the first exception they raise is kept in `pending` and raises
/// `stop`. `None` if the task ended without a result (it cannot: its panics are caught).
pub fn wait_for<'scope, T, F>(
    s: &rayon::Scope<'scope>,
    f: F,
    stop: &'scope Stop,
    pending: &mut Option<PyErr>,
) -> Outcome<T>
where
    T: Send + 'scope,
    F: FnOnce(&Stop) -> rrcore::Result<T> + Send + 'scope,
{
    let (tx, rx) = channel();
    s.spawn(move |_| {
        let _ = tx.send(catch_unwind(AssertUnwindSafe(|| f(stop))));
    });
    loop {
        match rx.recv_timeout(SIGNAL_POLL) {
            Ok(r) => return Some(r),
            Err(RecvTimeoutError::Timeout) => {
                if pending.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        *pending = Some(e);
                        stop.raise();
                    }
                }
            }
            Err(RecvTimeoutError::Disconnected) => return None,
        }
    }
}

/// Outputs of at most this many bytes in all are allocated directly (see [`zeros`]).
const SMALL_OUTPUT: usize = 1 << 16;

/// `k` output arrays of `len` zeros, allocated by numpy (`numpy.zeros`: its allocator asks the
/// kernel for huge pages on large arrays, so the core's first writes fault ~500 times less
/// than into a fresh `Vec`). The size is checked first; a failed allocation is a MemoryError
/// naming the bytes asked for (rust-numpy's own constructors panic on a null pointer).
pub fn zeros<'py, T: numpy::Element>(
    py: Python<'py>,
    k: usize,
    len: usize,
    dtype: &str,
    what: &str,
) -> PyResult<Vec<Bound<'py, PyArray1<T>>>> {
    let size = std::mem::size_of::<T>();
    let bytes = k
        .checked_mul(len)
        .and_then(|v| v.checked_mul(size))
        .filter(|&b| b <= isize::MAX as usize);
    let describe =
        |b: String| format!("cannot allocate {b} for {what} ({k} arrays of {len} values)");
    let Some(bytes) = bytes else {
        return Err(PyMemoryError::new_err(describe(format!(
            "{k} x {len} x {size} bytes (more than the address space)"
        ))));
    };
    let mut out = Vec::new();
    out.try_reserve_exact(k)
        .map_err(|_| PyMemoryError::new_err(describe(format!("{bytes} bytes"))))?;
    if bytes <= SMALL_OUTPUT {
        // Small: no huge pages to gain, and importing numpy.zeros costs more than the call.
        for _ in 0..k {
            out.push(PyArray1::<T>::zeros(py, len, false));
        }
        return Ok(out);
    }
    let numpy_zeros = py.import("numpy")?.getattr("zeros")?;
    for _ in 0..k {
        let a = numpy_zeros.call1((len, dtype)).map_err(|e| {
            if e.is_instance_of::<PyMemoryError>(py) {
                PyMemoryError::new_err(describe(format!("{bytes} bytes")))
            } else {
                e
            }
        })?;
        out.push(a.cast_into::<PyArray1<T>>()?);
    }
    Ok(out)
}

/// `K` new float64 output arrays of `len` zeros ([`zeros`]; `what` names them in a
/// MemoryError), handed to `fill` as mutable slices: the arrays, once it has filled them.
pub fn filled<'py, const K: usize>(
    py: Python<'py>,
    len: usize,
    what: &str,
    fill: impl FnOnce([&mut [f64]; K]) -> PyResult<()>,
) -> PyResult<Vec<Bound<'py, PyArray1<f64>>>> {
    let arrays = zeros::<f64>(py, K, len, "float64", what)?;
    {
        let mut w = writers(&arrays);
        let Ok(bufs) = <[&mut [f64]; K]>::try_from(slices(py, &mut w)?) else {
            let msg = format!("{K} output buffers expected");
            return Err(rr_err(py, Class::Internal, msg));
        };
        fill(bufs)?;
    }
    Ok(arrays)
}

/// Mutable views of freshly made output arrays (no other reference to them exists yet).
pub fn writers<'py>(arrays: &[Bound<'py, PyArray1<f64>>]) -> Vec<PyReadwriteArray1<'py, f64>> {
    arrays.iter().map(|a| a.readwrite()).collect()
}

pub fn slices<'a>(
    py: Python<'_>,
    w: &'a mut [PyReadwriteArray1<'_, f64>],
) -> PyResult<Vec<&'a mut [f64]>> {
    w.iter_mut()
        .map(|a| {
            a.as_slice_mut()
                .map_err(|_| rr_err(py, Class::Internal, "output array is not contiguous"))
        })
        .collect()
}
