//! Scheduling priority of the evolution's threads: an interactive front end lowers it so that its drawing and input come first.
//!
//! On Linux the nice value is per thread (`setpriority(PRIO_PROCESS, tid, …)`), so the
//! evaluation threads can be niced while the UI thread and the rasteriser's threads keep the
//! default. Elsewhere these calls do nothing and say so.

/// The nice value the GUI gives its evolution threads: the scheduler then serves the UI
/// (about ten times the weight) whenever it wants the CPU, and evolution gets the rest.
pub const GUI_EVOLUTION_NICE: i32 = 10;

/// Sets the calling thread's nice value (higher is lower priority); `false` where that is not
/// possible (another platform, or raising priority without the right).
pub fn set_current_thread_nice(nice: i32) -> bool {
    #[cfg(target_os = "linux")]
    {
        rustix::process::setpriority_process(Some(rustix::thread::gettid()), nice).is_ok()
    }
    #[cfg(not(target_os = "linux"))]
    {
        let _ = nice;
        false
    }
}

/// The calling thread's nice value, where it can be read.
pub fn current_thread_nice() -> Option<i32> {
    #[cfg(target_os = "linux")]
    {
        rustix::process::getpriority_process(Some(rustix::thread::gettid())).ok()
    }
    #[cfg(not(target_os = "linux"))]
    {
        None
    }
}
