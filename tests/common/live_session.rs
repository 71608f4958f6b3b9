//! A live session fed a stream in process (tests/acquire.rs, tests/handheld.rs): the
//! bytes pushed in chunks of a given size, as a port delivers them, then the end.

use drillcal::live::{Event, ProfileChoice, Session, SessionOptions};

/// The session of `profile` at `dip_deg` after `bytes` pushed `chunk` bytes at a time, and
/// every event it gave (the end's too).
pub fn pushed(profile: ProfileChoice, dip_deg: f64, bytes: &[u8], chunk: usize) -> (Session, Vec<Event>) {
    let mut s = Session::new(SessionOptions::new(profile, dip_deg)).unwrap();
    let mut events = vec![];
    for c in bytes.chunks(chunk) {
        events.extend(s.push(c, None));
    }
    events.extend(s.finish());
    (s, events)
}
