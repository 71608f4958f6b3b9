//! `drillcal acquire` fed a stream through standard input or through a pseudo-terminal
//! pair made here (tests/acquire.rs, tests/handheld.rs). Each returns the session's
//! terminal output and its CSV; the raw log is beside the CSV (`SESSION.csv.raw`).

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

/// A fresh scratch folder for one test of `suite`.
pub fn dir(suite: &str, name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("drillcal-{suite}-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `drillcal acquire SOURCE --profile PROFILE --dip 73 --session SESSION`.
pub fn acquire(profile: &str, source: &[&str], session: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_drillcal"));
    c.arg("acquire").args(source).args(["--profile", profile, "--dip", "73", "--session"]).arg(session);
    c
}

/// `--input -` with `bytes` on standard input → (stdout, session CSV).
pub fn through_stdin(profile: &str, bytes: &[u8], session: &Path) -> (String, String) {
    let mut child = acquire(profile, &["--input", "-"], session).stdin(Stdio::piped()).stdout(Stdio::piped()).spawn().unwrap();
    let mut stdin = child.stdin.take().unwrap();
    let data = bytes.to_vec();
    // the session may end (its last station, or enough) before the stream: a broken pipe then is fine
    let writer = std::thread::spawn(move || {
        for c in data.chunks(700) {
            if stdin.write_all(c).is_err() {
                break;
            }
        }
    });
    let out = child.wait_with_output().unwrap();
    let _ = writer.join();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (String::from_utf8(out.stdout).unwrap(), std::fs::read_to_string(session).unwrap())
}

/// A pseudo-terminal pair: (master fd, slave fd, the slave's path), the slave in raw mode.
fn pty() -> (libc::c_int, libc::c_int, String) {
    let (mut master, mut slave) = (0, 0);
    let mut name = [0 as libc::c_char; 128];
    // SAFETY: openpty writes the two fds and the name (128 bytes is more than a pts path needs)
    let r = unsafe { libc::openpty(&mut master, &mut slave, name.as_mut_ptr(), std::ptr::null(), std::ptr::null()) };
    assert_eq!(r, 0, "openpty");
    // SAFETY: flags of the two fds just opened: not inherited by the session's process,
    // which must hold only its own open of the slave (else closing the master is no hang-up)
    unsafe {
        libc::fcntl(master, libc::F_SETFD, libc::FD_CLOEXEC);
        libc::fcntl(slave, libc::F_SETFD, libc::FD_CLOEXEC);
    }
    // SAFETY: termios of an open fd, set raw (no echo, no line editing)
    unsafe {
        let mut t: libc::termios = std::mem::zeroed();
        assert_eq!(libc::tcgetattr(slave, &mut t), 0);
        libc::cfmakeraw(&mut t);
        assert_eq!(libc::tcsetattr(slave, libc::TCSANOW, &t), 0);
    }
    // SAFETY: the name is NUL-terminated by openpty
    let path = unsafe { std::ffi::CStr::from_ptr(name.as_ptr()) }.to_string_lossy().into_owned();
    (master, slave, path)
}

/// `--port /dev/pts/N --baud 115200` fed `bytes` through the pair's master, which is then
/// closed (a hang-up) → (stdout, session CSV).
pub fn through_pty(profile: &str, bytes: &[u8], session: &Path) -> (String, String) {
    let (master, slave, path) = pty();
    let mut child =
        acquire(profile, &["--port", &path, "--baud", "115200"], session).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
    // let it open the port (the parent's slave fd keeps the terminal up meanwhile)
    std::thread::sleep(std::time::Duration::from_millis(700));
    // SAFETY: closing the fd this test opened; the master made non-blocking (a session that
    // is done stops reading before the stream's end)
    unsafe {
        libc::close(slave);
        libc::fcntl(master, libc::F_SETFL, libc::fcntl(master, libc::F_GETFL) | libc::O_NONBLOCK);
    }
    let mut rest = bytes;
    while !rest.is_empty() && child.try_wait().unwrap().is_none() {
        let c = &rest[..rest.len().min(256)];
        // SAFETY: writing a live buffer to the master fd this test opened
        let n = unsafe { libc::write(master, c.as_ptr().cast(), c.len()) };
        if n > 0 {
            rest = &rest[n as usize..];
        } else {
            std::thread::sleep(std::time::Duration::from_millis(5));
        }
    }
    // let the session read what is queued, then hang up (a session already done has ended)
    std::thread::sleep(std::time::Duration::from_millis(1500));
    // SAFETY: closing the fd this test opened
    unsafe { libc::close(master) };
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    (String::from_utf8(out.stdout).unwrap(), std::fs::read_to_string(session).unwrap())
}
