//! `SIGINT`, `SIGTERM` and `SIGHUP`: the command ends as the signal asks, and leaves
//! nothing behind.
//!
//! The three signals are blocked in every thread and taken by one thread of their own
//! with `sigwait`, where any code may run: it calls [`roblm::cleanup::interrupt`]
//! (Fast Downward's process groups killed, temporary folders and half-written outputs
//! removed), then lets the signal end the process with its default action, so the
//! caller sees "killed by SIGINT" as from any other program. Child processes start with
//! an empty signal mask (the standard library resets it), so the block does not reach
//! them.

/// Installs the handling thread. Call it before any other thread starts: threads
/// inherit the mask of the one that creates them.
pub fn install() {
    #[cfg(unix)]
    imp::install();
}

#[cfg(unix)]
mod imp {
    const SIGNALS: [libc::c_int; 3] = [libc::SIGINT, libc::SIGTERM, libc::SIGHUP];

    fn signal_set() -> libc::sigset_t {
        // SAFETY: sigemptyset initialises the set it is given; sigaddset adds valid
        // signal numbers to an initialised set.
        unsafe {
            let mut set: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut set);
            for s in SIGNALS {
                libc::sigaddset(&mut set, s);
            }
            set
        }
    }

    pub fn install() {
        let set = signal_set();
        // SAFETY: pthread_sigmask reads an initialised set; a null old set is allowed.
        let rc = unsafe { libc::pthread_sigmask(libc::SIG_BLOCK, &set, std::ptr::null_mut()) };
        if rc != 0 {
            log::warn!("cannot block interrupt signals: error {rc}");
            return;
        }
        let spawned = std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || loop {
                let mut signal: libc::c_int = 0;
                // SAFETY: sigwait reads an initialised set and writes one integer.
                if unsafe { libc::sigwait(&set, &mut signal) } != 0 {
                    continue;
                }
                roblm::cleanup::interrupt();
                end_by(signal);
            });
        if let Err(e) = spawned {
            log::warn!("cannot watch for interrupt signals: {e}");
            // Unblock again, so that the signals at least end the process.
            // SAFETY: as above.
            unsafe { libc::pthread_sigmask(libc::SIG_UNBLOCK, &set, std::ptr::null_mut()) };
        }
    }

    /// Ends the process by `signal`'s default action (termination).
    fn end_by(signal: libc::c_int) -> ! {
        // SAFETY: these calls take plain integers and initialised sets; restoring the
        // default action and raising the signal in this thread, which unblocks it,
        // terminates the whole process.
        unsafe {
            libc::signal(signal, libc::SIG_DFL);
            let mut only: libc::sigset_t = std::mem::zeroed();
            libc::sigemptyset(&mut only);
            libc::sigaddset(&mut only, signal);
            libc::pthread_sigmask(libc::SIG_UNBLOCK, &only, std::ptr::null_mut());
            libc::raise(signal);
        }
        // Not reached when the signal terminates the process; the shell's code if not.
        std::process::exit(128 + signal)
    }
}
