//! The timing thread's precise wait and its priority.

use std::fmt;
use std::time::{Duration, Instant};

/// Sleeps until `spin_margin` before `target`, then spins: sleeping alone wakes too late on a
/// loaded machine, spinning alone burns a core.
pub(crate) fn sleep_then_spin(target: Instant, spin_margin: Duration) {
    let wake = target.checked_sub(spin_margin).unwrap_or(target);
    let now = Instant::now();
    if wake > now {
        std::thread::sleep(wake - now);
    }
    while Instant::now() < target {
        std::hint::spin_loop();
    }
}

/// The scheduling class the timing thread got.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Priority {
    /// SCHED_FIFO at this priority.
    Realtime(i32),
    /// The normal time-sharing class, and why (not asked for, or not permitted).
    Normal(String),
}

impl fmt::Display for Priority {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Priority::Realtime(level) => write!(f, "real-time (SCHED_FIFO {level})"),
            Priority::Normal(reason) => write!(f, "normal ({reason})"),
        }
    }
}

/// SCHED_FIFO priority: above ordinary real-time helpers, below the kernel's own threads (50).
const FIFO_PRIORITY: i32 = 40;

/// Raises the calling thread to SCHED_FIFO when allowed, and sharpens its sleeps.
pub(crate) fn raise_priority(realtime: bool) -> Priority {
    // SAFETY: prctl(PR_SET_TIMERSLACK) only changes the calling thread's timer slack.
    unsafe {
        libc::prctl(libc::PR_SET_TIMERSLACK, 1 as libc::c_ulong);
    }
    if !realtime {
        return Priority::Normal("real-time priority not requested".into());
    }
    let param = libc::sched_param {
        sched_priority: FIFO_PRIORITY,
    };
    // SAFETY: pid 0 is the calling thread; `param` outlives the call.
    let result = unsafe { libc::sched_setscheduler(0, libc::SCHED_FIFO, &param) };
    if result == 0 {
        tracing::info!(
            "emitter timing thread runs at real-time priority (SCHED_FIFO {FIFO_PRIORITY})"
        );
        Priority::Realtime(FIFO_PRIORITY)
    } else {
        let error = std::io::Error::last_os_error();
        tracing::warn!(
            "emitter timing thread could not get real-time priority ({error}); toggles may jitter \
             under load. Allow it with `sudo setcap cap_sys_nice+ep <program>` or an `rtprio` \
             limit in /etc/security/limits.conf"
        );
        Priority::Normal(format!("SCHED_FIFO refused: {error}"))
    }
}
