//! Fuzz harness of the session log reader (`read_session`): mutations of the committed session
//! logs (the study-export fixtures, written by the console) and logs spliced line by line from
//! them. `cargo xtask fuzz` runs it longer.

use std::path::Path;
use std::time::Duration;

use fuzz_support::{Fuzz, Rng, read_corpus};

use super::{MAX_LINE_BYTES, read_session};
use crate::logs::session::Event;

fn corpus() -> Vec<Vec<u8>> {
    let sessions = Path::new(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures/sessions");
    let mut files = fuzz_support::files_in(&sessions.join("bartender"), ".jsonl");
    files.extend(fuzz_support::files_in(&sessions.join("garbled"), ".jsonl"));
    read_corpus(files)
}

/// A log of random lines of the corpus, in random order, starting with a session start half the
/// time, sometimes cut off in its last line.
fn spliced_log(rng: &mut Rng, lines: &[Vec<u8>]) -> Vec<u8> {
    let mut log = Vec::new();
    if rng.one_in(2) {
        log.extend_from_slice(&lines[0]);
        log.push(b'\n');
    }
    for _ in 0..rng.below(40) {
        log.extend_from_slice(rng.pick(lines).as_slice());
        log.push(b'\n');
    }
    if rng.one_in(4) {
        let cut = rng.below(log.len() + 1);
        log.truncate(cut);
    }
    log
}

/// Reads `input` from a file; an accepted log starts with its session start, its records agree on
/// the participant and interface, and a cut-off tail is its last line.
fn check(input: &[u8], path: &Path) -> bool {
    std::fs::write(path, input).unwrap();
    let Ok(session) = read_session(path) else { return false };
    assert!(matches!(session.records[0].event, Event::SessionStart { .. }));
    assert!(session.records.iter().all(|r| r.participant == session.participant && r.interface == session.interface));
    if let Some(tail) = session.truncated_tail {
        assert_eq!(tail.line, session.records.len() + 1, "the cut-off line is the last");
        assert!(tail.bytes <= MAX_LINE_BYTES && !input.ends_with(b"\n"));
    }
    true
}

#[test]
fn fuzz_session_reader_never_panics_and_accepts_only_consistent_logs() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("session.jsonl");
    let corpus = corpus();
    let lines: Vec<Vec<u8>> =
        corpus[0].split(|&byte| byte == b'\n').filter(|l| !l.is_empty()).map(<[u8]>::to_vec).collect();
    let report = Fuzz::new("session", corpus)
        .generator(|rng| spliced_log(rng, &lines))
        .max_len(2 * MAX_LINE_BYTES)
        .case_limit(Duration::from_secs(1))
        .cases(4_000)
        .run(|input| check(input, &path));
    assert!(report.accepted > 0, "no case was accepted: {report}");
}
