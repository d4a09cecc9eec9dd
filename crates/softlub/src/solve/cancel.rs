//! Cancelling a run from another thread.
//!
//! A sweep is given its cancellation flag ([`crate::sweep::exec`]); a single
//! run is not given one through its options, so that [`crate::Problem`] and
//! [`crate::solve::SolveOptions`] stay plain values. Instead the caller runs
//! the solve inside [`with_flag`]: every integrator loop of that thread (the
//! ODE driver and the full model) looks at the flag before each step and,
//! once it is set, returns [`Error::Cancelled`]. A web server sets it when
//! the client goes away or the request's time limit passes.
//!
//! ```
//! use softlub::{solve::cancel, Error, Preset, Problem};
//! use std::sync::{atomic::AtomicBool, Arc};
//! let flag = Arc::new(AtomicBool::new(true)); // already cancelled
//! let p = Problem::from_preset(Preset::Fig7);
//! let r = cancel::with_flag(flag, || p.solve());
//! assert_eq!(r.unwrap_err(), Error::Cancelled);
//! assert!(p.solve().is_ok()); // outside with_flag nothing is cancelled
//! ```

use crate::error::{Error, Result};
use std::cell::RefCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

thread_local! {
    static FLAG: RefCell<Option<Arc<AtomicBool>>> = const { RefCell::new(None) };
}

/// Restores the previous flag of this thread when dropped (also on panics).
struct Restore(Option<Arc<AtomicBool>>);

impl Drop for Restore {
    fn drop(&mut self) {
        let prev = self.0.take();
        FLAG.with(|f| *f.borrow_mut() = prev);
    }
}

/// Run `f` with `flag` as this thread's cancellation flag: the runs `f`
/// makes on this thread return [`Error::Cancelled`] at their next step once
/// the flag is set.
pub fn with_flag<T>(flag: Arc<AtomicBool>, f: impl FnOnce() -> T) -> T {
    let prev = FLAG.with(|c| c.borrow_mut().replace(flag));
    let _restore = Restore(prev);
    f()
}

/// Whether this thread's run has been cancelled.
pub fn requested() -> bool {
    FLAG.with(|c| {
        c.borrow()
            .as_ref()
            .is_some_and(|f| f.load(Ordering::Relaxed))
    })
}

/// `Err(Error::Cancelled)` once this thread's run has been cancelled.
///
/// # Errors
/// [`Error::Cancelled`].
pub(crate) fn check() -> Result<()> {
    if requested() {
        Err(Error::Cancelled)
    } else {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::solve::ModelKind;
    use crate::{Preset, Problem};

    #[test]
    fn a_flag_set_mid_run_stops_the_full_model() {
        let flag = Arc::new(AtomicBool::new(false));
        // Seconds of work on this fine grid (milliseconds per step).
        let mut p = Problem::from_preset(Preset::Fig2).with_model(ModelKind::Full);
        p.opts.t_end = 1000.0;
        p.full.n_grid = 8001;
        let setter = {
            let flag = flag.clone();
            std::thread::spawn(move || {
                std::thread::sleep(std::time::Duration::from_millis(50));
                flag.store(true, Ordering::Relaxed);
            })
        };
        let t0 = std::time::Instant::now();
        let r = with_flag(flag, || p.solve());
        setter.join().unwrap();
        assert_eq!(r.unwrap_err(), Error::Cancelled);
        assert!(t0.elapsed() < std::time::Duration::from_secs(5));
        assert!(!requested(), "the flag outlived with_flag");
    }
}
