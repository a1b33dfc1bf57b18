//! CPU time, what the work costs when other processes share the cores: of the calling thread
//! (`libc::CLOCK_THREAD_CPUTIME_ID`) or of the whole process (`libc::CLOCK_PROCESS_CPUTIME_ID`).

pub fn cpu_seconds(clock: libc::clockid_t) -> f64 {
    let mut now = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: `now` is a valid timespec to write; both clock ids are constants Linux knows.
    let status = unsafe { libc::clock_gettime(clock, &mut now) };
    assert_eq!(status, 0, "the CPU clocks are always there on Linux");
    now.tv_sec as f64 + now.tv_nsec as f64 * 1e-9
}
