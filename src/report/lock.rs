//! The report directory's lock: one run writes a report directory at a time. The lock is an
//! advisory `flock` on `<out>/umbra.lock` (which holds the owner's pid, for the refusal's
//! message); the kernel releases it when its process ends however it ends, so the file a dead
//! run leaves behind blocks nobody. Taking it also proves that the directory is writable,
//! before any work.

use std::fs::{File, OpenOptions, TryLockError};
use std::io::{Read, Seek, Write};
use std::path::{Path, PathBuf};

/// The lock file's name in a report directory.
pub const LOCK_FILE: &str = "umbra.lock";

/// Held while a run writes its report directory; released when dropped.
#[derive(Debug)]
pub struct ReportLock {
    path: PathBuf,
    _file: File,
}

impl ReportLock {
    /// Creates `out` if needed, takes its lock (refusing at once, naming the lock file and its
    /// holder, when another run holds it) and checks that files can be written and renamed
    /// there.
    pub fn acquire(out: &Path) -> Result<ReportLock, String> {
        let refuse =
            |what: &str, e: std::io::Error| format!("{}: cannot {what}: {e}", out.display());
        std::fs::create_dir_all(out).map_err(|e| refuse("create the report directory", e))?;
        let path = out.join(LOCK_FILE);
        let mut file = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .open(&path)
            .map_err(|e| format!("{}: cannot open the report lock: {e}", path.display()))?;
        match file.try_lock() {
            Ok(()) => {}
            Err(TryLockError::WouldBlock) => {
                let mut holder = String::new();
                let _ = file.read_to_string(&mut holder);
                let holder = holder.trim();
                return Err(format!(
                    "{}: another umbra run ({}) is writing this report; wait for it to finish or \
                     choose another --out",
                    path.display(),
                    if holder.is_empty() {
                        "pid unknown".to_string()
                    } else {
                        format!("pid {holder}")
                    }
                ));
            }
            Err(TryLockError::Error(e)) => {
                return Err(format!("{}: cannot lock: {e}", path.display()))
            }
        }
        let own_pid = |f: &mut File| -> std::io::Result<()> {
            f.set_len(0)?;
            f.rewind()?;
            writeln!(f, "{}", std::process::id())?;
            f.sync_all()
        };
        own_pid(&mut file).map_err(|e| format!("{}: cannot write: {e}", path.display()))?;
        super::dir::write_atomic(&out.join(".umbra-write-check"), b"")
            .and_then(|()| std::fs::remove_file(out.join(".umbra-write-check")))
            .map_err(|e| refuse("write the report", e))?;
        Ok(ReportLock { path, _file: file })
    }

    /// The lock file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}
