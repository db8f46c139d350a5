//! The GL backend's call recording and its bare replay (what `umbra bench` compares the harness
//! against): replaying a case's tape on the same context reads back exactly what the case read,
//! and the tape holds the case's draws and read-backs. A driver is chosen when libEGL loads, so
//! the body runs in a child process with llvmpipe's environment, as in `gl_smoke`.

use umbra_backends::gl::{digest, Call};
use umbra_backends::{Backend, Outcome, Stack};
use umbra_cases::ir::{Command, Format, ReadBuffer, Texels};

use crate::gl_support::{in_child, open_in_child};

#[test]
fn llvmpipe_replay_reads_what_the_case_read() {
    in_child("gl_tape::child", Stack::gl_llvmpipe());
}

#[test]
#[ignore = "run by llvmpipe_replay_reads_what_the_case_read in a child process"]
fn child() {
    let Some((_, mut gl)) = open_in_child() else {
        return;
    };
    let scenes = umbra_cases::strategy::generate(5, 60);
    let mut ran = 0;
    for scene in &scenes {
        // A plain run first, so that the recorded run is a warm one like the benchmark's.
        let plain = gl.run(scene);
        let (outcome, tape) = gl.run_recorded(scene);
        // (Compared with assert!, not assert_eq!: a diff of two read-backs is megabytes.)
        assert!(
            plain == outcome,
            "{}: recording changed the result",
            scene.name
        );
        let Outcome::Ran(out) = outcome else {
            continue;
        };
        ran += 1;
        // One glDrawArrays per Draw command (every draw has vertices).
        let draws = scene
            .commands
            .iter()
            .filter(|c| matches!(c, Command::Draw(_)))
            .count();
        let recorded_draws = tape
            .calls
            .iter()
            .filter(|c| matches!(c, Call::DrawArrays { .. }))
            .count();
        assert_eq!(draws, recorded_draws, "{}", scene.name);
        // Every read-back is one glReadPixels (a failed one reads a 1x1 scratch texel instead).
        let digests = tape.read_digests();
        let reads = scene
            .commands
            .iter()
            .filter(|c| matches!(c, Command::ReadBack(_)))
            .count();
        assert_eq!(digests.len(), reads, "{}", scene.name);
        // The recorded bytes are the case's result: an RGBA8 colour read is its texels as bytes.
        for r in &out.readbacks {
            if r.buffer == ReadBuffer::Color && r.format == Format::Rgba8 {
                let Texels::Unorm(t) = &r.image.texels else {
                    panic!("{}: RGBA8 read back as {:?}", scene.name, r.image.texels)
                };
                let bytes: Vec<u8> = t.iter().map(|&v| v as u8).collect();
                let k = scene.commands[..r.command]
                    .iter()
                    .filter(|c| matches!(c, Command::ReadBack(_)))
                    .count();
                assert_eq!(digest(&bytes), digests[k], "{}: read {k}", scene.name);
            }
        }
        // Replayed bare, and with the queries, the case reads the same bytes.
        gl.make_current(tape.width, tape.height)
            .expect("the pbuffer exists");
        for queries in [false, true] {
            let replayed = gl.replay(&tape, queries).expect("the replay runs");
            let got: Vec<u64> = replayed.iter().map(|b| digest(b)).collect();
            assert_eq!(got, digests, "{}: replay (queries {queries})", scene.name);
        }
        // The replay left the context clean: the next plain run gives the same result.
        assert!(
            gl.run(scene) == Outcome::Ran(out),
            "{}: a run after the replay differs",
            scene.name
        );
    }
    assert!(ran > 50, "only {ran} of {} scenes ran", scenes.len());
}
