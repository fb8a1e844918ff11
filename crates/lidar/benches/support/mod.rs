//! CPU-time measurement shared by the benches: criterion's `Measurement` on
//! the calling thread's or the whole process's CPU clock (ns).

use criterion::measurement::{Measurement, ValueFormatter, WallTime};
use criterion::Throughput;

/// CPU time of this thread or of the whole process (ns), from `clock_gettime`.
#[derive(Clone, Copy)]
pub struct CpuTime {
    /// `true`: the whole process (all threads); `false`: the calling thread.
    pub process: bool,
}

#[cfg(target_os = "linux")]
#[allow(unsafe_code)] // one FFI call to the CPU clock (the workspace denies unsafe)
fn cpu_ns(process: bool) -> u64 {
    #[repr(C)]
    struct Timespec {
        tv_sec: i64,
        tv_nsec: i64,
    }
    extern "C" {
        fn clock_gettime(clock: i32, tp: *mut Timespec) -> i32;
    }
    // CLOCK_PROCESS_CPUTIME_ID = 2, CLOCK_THREAD_CPUTIME_ID = 3 (Linux).
    let mut t = Timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: a valid clock id and a valid pointer to a timespec.
    let rc = unsafe { clock_gettime(if process { 2 } else { 3 }, &mut t) };
    assert_eq!(rc, 0, "clock_gettime failed");
    t.tv_sec as u64 * 1_000_000_000 + t.tv_nsec as u64
}

#[cfg(not(target_os = "linux"))]
fn cpu_ns(_process: bool) -> u64 {
    // No portable CPU clock: fall back to wall time.
    use std::sync::OnceLock;
    static T0: OnceLock<std::time::Instant> = OnceLock::new();
    T0.get_or_init(std::time::Instant::now).elapsed().as_nanos() as u64
}

struct NsFormatter;

impl ValueFormatter for NsFormatter {
    fn scale_values(&self, typical: f64, values: &mut [f64]) -> &'static str {
        WallTime.formatter().scale_values(typical, values)
    }
    fn scale_throughputs(&self, typical: f64, t: &Throughput, values: &mut [f64]) -> &'static str {
        WallTime.formatter().scale_throughputs(typical, t, values)
    }
    fn scale_for_machines(&self, values: &mut [f64]) -> &'static str {
        WallTime.formatter().scale_for_machines(values)
    }
}

impl Measurement for CpuTime {
    type Intermediate = u64;
    type Value = u64;
    fn start(&self) -> u64 {
        cpu_ns(self.process)
    }
    fn end(&self, i: u64) -> u64 {
        cpu_ns(self.process).saturating_sub(i)
    }
    fn add(&self, a: &u64, b: &u64) -> u64 {
        a + b
    }
    fn zero(&self) -> u64 {
        0
    }
    fn to_f64(&self, v: &u64) -> f64 {
        *v as f64
    }
    fn formatter(&self) -> &dyn ValueFormatter {
        &NsFormatter
    }
}
