//! The few HiGHS calls the `highs` crate does not wrap: the callbacks for
//! progress and cancellation, the int64 node count, the per-thread
//! scheduler (NOTES-crates.md §4) and the IIS. The only `unsafe` code of the
//! MIP lives here.
#![allow(unsafe_code)]

use std::ffi::{c_char, c_int, c_void};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

use highs_sys::{HighsCallbackDataIn, HighsCallbackDataOut};

use super::model::{Row, Sense};
use crate::solve::{Progress, ProgressEvent};

/// Seconds of HiGHS running time between two heartbeats.
const BEAT_S: f64 = 0.25;

/// What the callback needs: where progress goes, the cancel flag, and how
/// HiGHS's numbers map to f and to the context's clock.
pub(crate) struct Watch<'a> {
    /// Progress sink.
    pub progress: &'a dyn Progress,
    /// Set from outside to stop soon.
    pub cancel: &'a AtomicBool,
    /// Constant of f that HiGHS's objective lacks.
    pub offset: f64,
    /// The context's elapsed seconds when HiGHS started.
    pub t0: f64,
    /// Mutable state (the callback may run on a HiGHS worker thread).
    state: Mutex<Seen>,
}

#[derive(Default)]
struct Seen {
    last_beat: f64,
    bound: f64,
    best: f64,
}

impl<'a> Watch<'a> {
    /// A watch reporting to `progress` and obeying `cancel`.
    pub fn new(
        progress: &'a dyn Progress,
        cancel: &'a AtomicBool,
        offset: f64,
        t0: f64,
    ) -> Watch<'a> {
        let seen = Seen {
            last_beat: f64::NEG_INFINITY,
            bound: f64::NEG_INFINITY,
            best: f64::INFINITY,
        };
        Watch {
            progress,
            cancel,
            offset,
            t0,
            state: Mutex::new(seen),
        }
    }

    /// True when cancelled.
    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }

    fn on(&self, kind: c_int, out: &HighsCallbackDataOut) -> bool {
        let elapsed_s = self.t0 + out.running_time;
        let interrupt = kind == highs_sys::kHighsCallbackMipInterrupt as c_int
            || kind == highs_sys::kHighsCallbackSimplexInterrupt as c_int;
        let Ok(mut seen) = self.state.lock() else {
            return false;
        };
        if kind == highs_sys::kHighsCallbackMipImprovingSolution as c_int
            && out.mip_primal_bound < seen.best
        {
            seen.best = out.mip_primal_bound;
            let iteration = u64::try_from(out.mip_node_count).unwrap_or(0);
            let objective = out.mip_primal_bound + self.offset;
            self.progress.report(ProgressEvent::NewBest {
                iteration,
                objective,
                feasible: true,
                elapsed_s,
                route: None,
            });
        }
        if kind == highs_sys::kHighsCallbackMipInterrupt as c_int
            && out.running_time >= seen.last_beat + BEAT_S
        {
            seen.last_beat = out.running_time;
            if out.mip_dual_bound.is_finite() && out.mip_dual_bound > seen.bound {
                seen.bound = out.mip_dual_bound;
                let bound = out.mip_dual_bound + self.offset;
                self.progress
                    .report(ProgressEvent::Bound { bound, elapsed_s });
            }
            let best = if seen.best.is_finite() {
                seen.best + self.offset
            } else {
                f64::INFINITY
            };
            let iteration = u64::try_from(out.mip_node_count).unwrap_or(0);
            let estimate = if out.mip_gap.is_finite() {
                (1.0 - out.mip_gap).clamp(0.0, 1.0)
            } else {
                0.0
            };
            self.progress.report(ProgressEvent::Iteration {
                iteration,
                best,
                elapsed_s,
                estimate,
            });
        }
        interrupt && self.cancel.load(Ordering::Relaxed)
    }
}

/// The C callback: forwards to [`Watch::on`] and sets the interrupt flag.
unsafe extern "C" fn callback(
    kind: c_int,
    _message: *const c_char,
    out: *const HighsCallbackDataOut,
    data_in: *mut HighsCallbackDataIn,
    user: *mut c_void,
) {
    // SAFETY: `user` is the `&Watch` that `solve` registered, which outlives
    // the solve (the callback is removed before `solve` returns); `out` is
    // either null or valid for the duration of the call, by the HiGHS API.
    let (watch, out) = unsafe { ((user as *const Watch).as_ref(), out.as_ref()) };
    let (Some(watch), Some(out)) = (watch, out) else {
        return;
    };
    // A panic must not unwind into C.
    let stop = catch_unwind(AssertUnwindSafe(|| watch.on(kind, out))).unwrap_or(false);
    if stop && !data_in.is_null() {
        // SAFETY: non-null `data_in` points to HiGHS's input struct for this
        // call; setting `user_interrupt` is how the API asks HiGHS to stop.
        unsafe { (*data_in).user_interrupt = 1 };
    }
}

/// Releases this thread's HiGHS scheduler, so that the next solve on the
/// thread may use any thread count (NOTES-crates.md §4).
pub(crate) fn reset_scheduler() {
    // SAFETY: called on the thread that owns its scheduler, outside any HiGHS
    // run on this thread (every solve of this crate is synchronous).
    unsafe { highs_sys::Highs_resetThreadScheduler(1) };
}

/// The callbacks this module starts.
const KINDS: [u32; 3] = [
    highs_sys::kHighsCallbackMipImprovingSolution as u32,
    highs_sys::kHighsCallbackMipInterrupt as u32,
    highs_sys::kHighsCallbackSimplexInterrupt as u32,
];

/// Solves `model` with progress and cancellation through `watch`; the
/// scheduler is reset before and after.
pub(crate) fn solve(
    mut model: highs::Model,
    watch: &Watch,
) -> Result<highs::SolvedModel, highs::HighsStatus> {
    reset_scheduler();
    let ptr = model.as_mut_ptr();
    // SAFETY: `ptr` is the live HiGHS instance owned by `model`; `watch`
    // outlives the run below, and the callback is removed before returning.
    unsafe {
        highs_sys::Highs_setCallback(ptr, Some(callback), watch as *const Watch as *mut c_void);
        for k in KINDS {
            highs_sys::Highs_startCallback(ptr, k as c_int);
        }
    }
    let solved = model.try_solve();
    if let Ok(s) = &solved {
        let ptr = s.as_ptr() as *mut c_void;
        // SAFETY: the same live instance; stopping callbacks and clearing the
        // user pointer means nothing refers to `watch` after this.
        unsafe {
            for k in KINDS {
                highs_sys::Highs_stopCallback(ptr, k as c_int);
            }
            highs_sys::Highs_setCallback(ptr, None, std::ptr::null_mut());
        }
    }
    reset_scheduler();
    solved
}

/// Branch-and-bound nodes of a finished solve (an int64 info value).
pub(crate) fn node_count(solved: &highs::SolvedModel) -> u64 {
    let mut n: i64 = 0;
    // SAFETY: a live instance, a NUL-terminated info name, and a valid out pointer.
    let status = unsafe {
        highs_sys::Highs_getInt64InfoValue(solved.as_ptr(), c"mip_node_count".as_ptr(), &mut n)
    };
    if status == highs_sys::kHighsStatusOk as c_int {
        u64::try_from(n).unwrap_or(0)
    } else {
        0
    }
}

/// The rows of an irreducible infeasible subsystem of the LP relaxation, if
/// HiGHS finds one (empty when the relaxation is feasible). `rows` is the
/// model's row count.
///
/// Only the row indices are asked for. HiGHS 1.16's `Highs_getIis` copies
/// the column and row *status* arrays for every column and row of the LP
/// even when its IIS holds none (after a cleared IIS), reading past the end
/// of an empty vector: the 2,000-trip property run crashed there. A null
/// pointer tells it to skip those copies.
pub(crate) fn iis_rows(solved: &mut highs::SolvedModel, rows: usize) -> Vec<usize> {
    let ptr = solved.as_mut_ptr();
    let strategy = highs_sys::kHighsIisStrategyFromLpRowPriority;
    let (mut ncol, mut nrow) = (0, 0);
    // SAFETY: a live instance; the getter only reads.
    let hrows = unsafe { highs_sys::Highs_getNumRow(ptr) };
    // Room for every row of our model and of HiGHS's (which may hold cuts):
    // an IIS is a subset of them.
    let len = rows.max(usize::try_from(hrows).unwrap_or(0)).max(1);
    let mut row_index = vec![0; len];
    let null = std::ptr::null_mut();
    // SAFETY: a live instance; `row_index` has room for every row, which
    // bounds what HiGHS writes there; every other output is null, which the
    // C API checks before writing.
    let status = unsafe {
        highs_sys::Highs_setIntOptionValue(ptr, c"iis_strategy".as_ptr(), strategy);
        highs_sys::Highs_getIis(
            ptr,
            &mut ncol,
            &mut nrow,
            null,
            row_index.as_mut_ptr(),
            null,
            null,
            null,
            null,
        )
    };
    if status == highs_sys::kHighsStatusError as c_int {
        return Vec::new();
    }
    let nrow = usize::try_from(nrow).unwrap_or(0).min(len);
    row_index[..nrow]
        .iter()
        .filter_map(|&r| usize::try_from(r).ok())
        .collect()
}

/// Appends a row to a model (keeping HiGHS's basis for the next solve);
/// false when HiGHS refuses it.
pub(crate) fn add_row(model: &mut highs::Model, row: &Row) -> bool {
    let (lo, hi) = match row.sense {
        Sense::Le => (f64::NEG_INFINITY, row.rhs),
        Sense::Ge => (row.rhs, f64::INFINITY),
        Sense::Eq => (row.rhs, row.rhs),
    };
    let Ok(index) = row
        .terms
        .iter()
        .map(|t| c_int::try_from(t.0))
        .collect::<Result<Vec<c_int>, _>>()
    else {
        return false;
    };
    let value: Vec<f64> = row.terms.iter().map(|t| t.1).collect();
    let Ok(len) = c_int::try_from(index.len()) else {
        return false;
    };
    // SAFETY: a live instance; `index` and `value` have `len` entries each
    // and outlive the call, which copies them.
    let status = unsafe {
        highs_sys::Highs_addRow(
            model.as_mut_ptr(),
            lo,
            hi,
            len,
            index.as_ptr(),
            value.as_ptr(),
        )
    };
    status != highs_sys::kHighsStatusError as c_int
}
