//! SIGINT and SIGTERM during a run: the first sets the process's interrupt flag (which the run
//! loops check between cases and the worker client while it waits), so that the report is
//! written with every finished case and marked interrupted; a second one while the flag is set
//! ends the process at once. The exit status of an interrupted run is 128 + the signal.

use std::sync::atomic::AtomicBool;
use std::sync::{Arc, OnceLock};

use signal_hook::consts::{SIGINT, SIGTERM};
use umbra_backends::worker::Interrupt;

/// Installs the handlers (once per process) and returns the process's flag.
pub fn install() -> Result<Interrupt, String> {
    static INSTALLED: OnceLock<Result<(), String>> = OnceLock::new();
    let flag = Interrupt::process();
    INSTALLED
        .get_or_init(|| {
            let again = Arc::new(AtomicBool::new(false));
            for signal in [SIGINT, SIGTERM] {
                let status = exit_status(signal) as i32;
                signal_hook::flag::register_conditional_shutdown(signal, status, again.clone())
                    .and_then(|_| signal_hook::flag::register(signal, again.clone()))
                    .and_then(|_| {
                        signal_hook::flag::register_usize(
                            signal,
                            flag.atomic().clone(),
                            signal as usize,
                        )
                    })
                    .map_err(|e| format!("cannot watch for signal {signal}: {e}"))?;
            }
            Ok(())
        })
        .clone()?;
    Ok(flag)
}

/// The exit status of a run interrupted by `signal`: 130 for SIGINT, 143 for SIGTERM.
pub fn exit_status(signal: i32) -> u8 {
    (128 + signal.clamp(0, 127)) as u8
}

/// Ends the process with [`exit_status`] when `interrupt` is set, after saying where the
/// (incomplete) report is; returns otherwise.
pub fn exit_if_interrupted(interrupt: &Interrupt, out: &std::path::Path) {
    if let Some(signal) = interrupt.signal() {
        eprintln!(
            "umbra: interrupted by {}; the report in {} holds every case that finished and is \
             marked INCOMPLETE",
            umbra_backends::worker::signal_name(signal),
            out.display()
        );
        std::process::exit(i32::from(exit_status(signal)));
    }
}
