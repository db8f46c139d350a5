//! The worker side: `umbra worker --stack NAME|DEFINITION` opens the stack's backend once and
//! answers requests from stdin on stdout until stdin closes.

use std::fs::File;
use std::io::{BufReader, BufWriter};
use std::os::fd::FromRawFd;

use super::protocol::{read_frame, write_frame, Request, Response};
use crate::Stack;

/// Serves requests until stdin ends; returns the process exit status. Anything the driver
/// prints on stdout is sent to stderr so that stdout carries frames only.
pub fn serve(stack: &Stack, test_hooks: bool) -> i32 {
    let output = match private_stdout() {
        Ok(f) => f,
        Err(e) => {
            eprintln!("umbra worker: cannot set up the frame channel on stdout: {e}");
            return 3;
        }
    };
    let mut output = BufWriter::new(output);
    let mut input = BufReader::new(std::io::stdin().lock());
    let mut backend = crate::open(stack);
    loop {
        let request: Request = match read_frame(&mut input) {
            Ok(Some(r)) => r,
            Ok(None) => return 0,
            Err(e) => {
                eprintln!("umbra worker ({}): bad request frame: {e}", stack.name());
                return 3;
            }
        };
        if let Err(e) = write_frame(&mut output, &Response::Received) {
            eprintln!(
                "umbra worker ({}): cannot acknowledge a request: {e}",
                stack.name()
            );
            return 3;
        }
        let response = match (request, &mut backend) {
            (Request::Abort | Request::Hang, _) if !test_hooks => Response::Refused(
                "test hooks are disabled (start the worker with --test-hooks)".into(),
            ),
            (Request::Abort, _) => {
                eprintln!(
                    "umbra worker ({}): aborting on request (test hook)",
                    stack.name()
                );
                std::process::abort();
            }
            (Request::Hang, _) => {
                eprintln!(
                    "umbra worker ({}): hanging on request (test hook)",
                    stack.name()
                );
                loop {
                    std::thread::sleep(std::time::Duration::from_secs(3600));
                }
            }
            (_, Err(e)) => Response::OpenFailed(e.clone()),
            (Request::Info, Ok(b)) => Response::Info(Box::new(b.info().clone())),
            (Request::Run(scene), Ok(b)) => match umbra_cases::validate::validate(&scene) {
                Err(e) => Response::Refused(format!(
                    "invalid scene '{}': {}: {}",
                    scene.name, e.path, e.message
                )),
                Ok(()) => Response::Outcome(Box::new(b.run(&scene))),
            },
        };
        if let Err(e) = write_frame(&mut output, &response) {
            eprintln!(
                "umbra worker ({}): cannot write a response: {e}",
                stack.name()
            );
            return 3;
        }
    }
}

/// A duplicate of the original stdout for frames; fd 1 itself now points at stderr.
fn private_stdout() -> std::io::Result<File> {
    // SAFETY: dup/dup2 on the process's own standard descriptors; the duplicate is owned by
    // the returned File alone.
    unsafe {
        let fd = libc::dup(1);
        if fd < 0 || libc::dup2(2, 1) < 0 {
            return Err(std::io::Error::last_os_error());
        }
        Ok(File::from_raw_fd(fd))
    }
}
