//! The worker protocol's frames: what is written reads back equal, a clean end of stream is
//! `None`, and a cut or oversized frame is an error instead of a hang or an allocation. (The
//! worker processes themselves are tested from the root package, which builds `umbra`.)

use std::io::Cursor;
use std::time::Instant;

use umbra_backends::worker::{read_frame, write_frame, Response, MAX_FRAME_BYTES};
use umbra_backends::Outcome;
use umbra_cases::ir::*;

/// A 256x256 RGBA32F read-back, the largest payload the suite's scenes send.
fn big_outcome() -> Outcome {
    let texels: Vec<f32> = (0..256 * 256 * 4)
        .map(|i| i as f32 * 0.37 - 1000.0)
        .collect();
    Outcome::Ran(RunOutput {
        readbacks: vec![Readback {
            command: 2,
            buffer: ReadBuffer::Color,
            format: Format::Rgba32f,
            image: Image {
                width: 256,
                height: 256,
                channels: 4,
                texels: Texels::Float(texels),
            },
            observed: Observation::Stored,
        }],
        diagnostics: vec![(1, Diagnostic::Error(GlError::InvalidOperation))],
    })
}

#[test]
fn frames_round_trip() {
    let response = Response::Outcome(Box::new(big_outcome()));
    let mut bytes = Vec::new();
    let t = Instant::now();
    write_frame(&mut bytes, &response).unwrap();
    write_frame(&mut bytes, &Response::Refused("second".into())).unwrap();
    let mut r = Cursor::new(bytes);
    let first: Response = read_frame(&mut r).unwrap().unwrap();
    eprintln!(
        "bincode frame of a 256x256 RGBA32F read-back: {} bytes, {:?} write+read",
        r.get_ref().len(),
        t.elapsed()
    );
    let Response::Outcome(o) = first else {
        panic!("first frame is {first:?}")
    };
    assert_eq!(*o, big_outcome());
    let second: Response = read_frame(&mut r).unwrap().unwrap();
    assert!(matches!(second, Response::Refused(ref s) if s == "second"));
    // Nothing left: a clean end of stream.
    assert!(read_frame::<Response>(&mut r).unwrap().is_none());
}

#[test]
fn a_cut_frame_is_an_error() {
    let mut bytes = Vec::new();
    write_frame(&mut bytes, &Response::Refused("cut".into())).unwrap();
    for keep in [2, 4, bytes.len() - 1] {
        let r = read_frame::<Response>(&mut Cursor::new(&bytes[..keep]));
        assert!(r.is_err(), "{keep} of {} bytes read as {r:?}", bytes.len());
    }
}

#[test]
fn an_oversized_announcement_is_refused_before_allocating() {
    let mut bytes = (MAX_FRAME_BYTES + 1).to_le_bytes().to_vec();
    bytes.extend([0; 8]);
    let e = read_frame::<Response>(&mut Cursor::new(bytes)).unwrap_err();
    assert!(e.to_string().contains("announced"), "{e}");
}

#[test]
fn a_garbled_body_is_an_error() {
    // Length 4, then a variant index no `Response` has.
    let bytes = [4, 0, 0, 0, 0xFF, 0xFF, 0xFF, 0xFF];
    assert!(read_frame::<Response>(&mut Cursor::new(bytes)).is_err());
}
