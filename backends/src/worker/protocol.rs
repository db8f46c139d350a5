//! The worker protocol: length-prefixed frames (u32 little-endian byte count, then a bincode 1
//! body) carrying a `Request` to the worker and a `Response` back: `Received`, then one answer
//! per request.

use std::io::{Read, Write};

use serde::{de::DeserializeOwned, Deserialize, Serialize};
use umbra_cases::ir::Scene;

use crate::{BackendInfo, Outcome};

/// Largest frame accepted (a 4096x4096 RGBA32F read-back is 256 MiB of f32, far above any
/// scene the suite runs; larger frames are a protocol error, not an allocation).
pub const MAX_FRAME_BYTES: u32 = 1 << 30;

/// What the harness asks of a worker.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Request {
    /// The backend's identity.
    Info,
    /// Run one validated scene from a clean state.
    Run(Box<Scene>),
    /// Test hook: abort the process (honoured only with --test-hooks).
    Abort,
    /// Test hook: stop answering (honoured only with --test-hooks).
    Hang,
}

/// A worker's answer. Every request is first acknowledged with `Received` (sent before the
/// request is handled), so that a worker that dies before it is charged to no case.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub enum Response {
    Received,
    Info(Box<BackendInfo>),
    Outcome(Box<Outcome>),
    /// The backend could not be opened in this worker; why (names the stack's package).
    OpenFailed(String),
    /// The request was refused (an invalid scene, a test hook without --test-hooks).
    Refused(String),
}

/// Writes one frame.
pub fn write_frame<T: Serialize>(w: &mut impl Write, value: &T) -> std::io::Result<()> {
    let body = bincode::serialize(value).map_err(std::io::Error::other)?;
    let len = u32::try_from(body.len())
        .ok()
        .filter(|&l| l <= MAX_FRAME_BYTES)
        .ok_or_else(|| {
            std::io::Error::other(format!("frame of {} bytes is too large", body.len()))
        })?;
    w.write_all(&len.to_le_bytes())?;
    w.write_all(&body)?;
    w.flush()
}

/// Reads one frame; `Ok(None)` at a clean end of stream (before a frame starts).
pub fn read_frame<T: DeserializeOwned>(r: &mut impl Read) -> std::io::Result<Option<T>> {
    let mut len = [0u8; 4];
    let mut got = 0;
    while got < 4 {
        match r.read(&mut len[got..])? {
            0 if got == 0 => return Ok(None),
            0 => return Err(std::io::ErrorKind::UnexpectedEof.into()),
            n => got += n,
        }
    }
    let len = u32::from_le_bytes(len);
    if len > MAX_FRAME_BYTES {
        return Err(std::io::Error::other(format!(
            "frame of {len} bytes announced, at most {MAX_FRAME_BYTES}"
        )));
    }
    let mut body = vec![0u8; len as usize];
    r.read_exact(&mut body)?;
    bincode::deserialize(&body)
        .map(Some)
        .map_err(|e| std::io::Error::other(format!("undecodable frame of {len} bytes: {e}")))
}
