//! CPU time for the timing examples: `clock_gettime` with nanosecond
//! resolution (`/proc/thread-self/schedstat` advances in whole scheduler
//! ticks on some kernels and `/proc/self/stat` in 10 ms clock ticks, too
//! coarse for runs of a few ms). NaN off 64-bit Linux.
//!
//! Included by the examples with `#[path = "common/cpu_time.rs"] mod cpu_time;`.

#[cfg(all(target_os = "linux", target_pointer_width = "64"))]
fn clock_seconds(clock: i32) -> f64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, ts: *mut Timespec) -> i32;
    }
    let mut ts = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `ts` is a valid, writable timespec (two 64-bit fields on 64-bit
    // Linux); glibc and musl both export clock_gettime, which std links.
    let rc = unsafe { clock_gettime(clock, &mut ts) };
    if rc == 0 {
        ts.tv_sec as f64 + ts.tv_nsec as f64 * 1e-9
    } else {
        f64::NAN
    }
}

#[cfg(not(all(target_os = "linux", target_pointer_width = "64")))]
fn clock_seconds(_clock: i32) -> f64 {
    f64::NAN
}

/// CPU seconds of the calling thread (`CLOCK_THREAD_CPUTIME_ID`).
#[allow(dead_code)]
pub fn thread_seconds() -> f64 {
    clock_seconds(3)
}

/// CPU seconds of the whole process, all threads (`CLOCK_PROCESS_CPUTIME_ID`).
#[allow(dead_code)]
pub fn process_seconds() -> f64 {
    clock_seconds(2)
}
