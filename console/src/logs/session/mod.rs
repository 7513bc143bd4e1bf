//! The session log: one append-only JSONL file per session, one [`Record`] per line.
//!
//! Every line is a JSON object with a common header — `t_ms` (milliseconds since the session
//! started, monotonic clock), `wall` (RFC 3339, UTC, milliseconds), `participant`, `interface`
//! (`nl`, `kinesthetic`, `draw` or `prog`) and `trial` — and an `event` tag with its fields:
//!
//! ```text
//! {"t_ms":0,"wall":"2026-05-04T09:30:00.000Z","participant":"P01","interface":"nl","trial":1,"event":"session_start","scene":"bartender","tool_version":"0.1.0"}
//! {"t_ms":0,"wall":"2026-05-04T09:30:00.000Z","participant":"P01","interface":"nl","trial":1,"event":"trial_start"}
//! {"t_ms":5210,"wall":"2026-05-04T09:30:05.210Z","participant":"P01","interface":"nl","trial":1,"event":"command","input":{"kind":"typed","text":"stay away from the glasses"}}
//! ```
//!
//! The events, in the order a session produces them: `session_start`, `trial_start`, `command`
//! (typed text or an audio file), `transcript`, `proposal` (both paths, target and similarity,
//! latency), `safety`, `confirm` / `reject`, `undo` / `redo`, `send`, `outcome` (with the executed
//! path), `trial_marked`, and `session_end`. [`SessionLog`] writes them; [`read_session`] reads a
//! file back.

#![cfg_attr(
    not(test),
    expect(
        dead_code,
        unused_imports,
        reason = "the reader's and the error enum's full surface is used by `sayshape study` and tests, not every build"
    )
)]

mod event;
mod reader;
mod writer;

pub use event::{
    CommandInput, Event, ExecutionResult, Interface, NameCorrection, RatingAnswer, RatingScope, Record, TrialMark,
    Waypoint,
};
pub use reader::{BadLines, SessionFile, TruncatedTail, read_session, read_session_with};
pub use writer::{SessionInfo, SessionLog};

/// What went wrong writing or reading a session log.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum SessionLogError {
    /// The participant id cannot be part of a file name.
    #[error("participant id '{participant}' must be 1 to 64 letters, digits, '-' or '_'")]
    InvalidParticipant {
        /// The id given.
        participant: String,
    },
    /// The log directory or file could not be created.
    #[error("cannot create session log {path}: {reason}")]
    Create {
        /// The directory or file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A record could not be written.
    #[error("cannot write to session log {path}: {reason}")]
    Write {
        /// The log file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// An event that only the log itself writes was passed to `append`.
    #[error("the '{tag}' event is written by SessionLog itself (create, start_trial, finish), not by append")]
    ReservedEvent {
        /// The event's tag.
        tag: &'static str,
    },
    /// The log file could not be read.
    #[error("cannot read session log {path}: {reason}")]
    Read {
        /// The log file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// A line (not the last) is not a valid record.
    #[error("{path}, line {line}: not a session record: {reason}")]
    Parse {
        /// The log file.
        path: String,
        /// The line number, from 1.
        line: usize,
        /// What the JSON parser said.
        reason: String,
    },
    /// The file holds no complete record.
    #[error("{path} holds no complete session record")]
    Empty {
        /// The log file.
        path: String,
    },
    /// The first record is not a `session_start`.
    #[error("{path}: the first record is '{found}', not 'session_start'")]
    MissingStart {
        /// The log file.
        path: String,
        /// The first record's event tag.
        found: &'static str,
    },
    /// A record names another participant or interface than the session's start.
    #[error("{path}, line {line}: {field} is '{found}' but the session started with '{expected}'")]
    Inconsistent {
        /// The log file.
        path: String,
        /// The line number, from 1.
        line: usize,
        /// `participant` or `interface`.
        field: &'static str,
        /// The value in the `session_start` record.
        expected: String,
        /// The value in this record.
        found: String,
    },
}

#[cfg(test)]
mod tests {
    use std::io::Write;

    use super::*;

    fn info() -> SessionInfo {
        SessionInfo { participant: "P07".into(), interface: Interface::Nl, first_trial: 1, scene: "bartender".into() }
    }

    fn typed(text: &str) -> Event {
        Event::Command { input: CommandInput::Typed { text: text.into() } }
    }

    #[test]
    fn appended_events_read_back_in_order_with_the_session_header() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = SessionLog::create(dir.path(), info()).unwrap();
        log.append(typed("go around the glasses")).unwrap();
        log.start_trial(2).unwrap();
        log.append(Event::TrialMarked { result: TrialMark::Success }).unwrap();
        let path = log.path().to_owned();
        log.finish().unwrap();

        let session = read_session(&path).unwrap();
        let tags: Vec<&str> = session.records.iter().map(|record| record.event.tag()).collect();
        assert_eq!(tags, ["session_start", "trial_start", "command", "trial_start", "trial_marked", "session_end"]);
        let trials: Vec<u32> = session.records.iter().map(|record| record.trial).collect();
        assert_eq!(trials, [1, 1, 1, 2, 2, 2]);
        assert_eq!(
            (session.participant.as_str(), session.interface, session.scene.as_str()),
            ("P07", Interface::Nl, "bartender")
        );
        assert!(session.records.windows(2).all(|pair| pair[0].t_ms <= pair[1].t_ms));
        assert!(session.records.iter().all(|record| record.wall.ends_with('Z') && record.wall.len() == 24));
        assert_eq!(session.truncated_tail, None);
    }

    #[test]
    fn each_append_reaches_the_file_before_the_log_is_closed() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = SessionLog::create(dir.path(), info()).unwrap();
        log.append(typed("a bit to the left")).unwrap();
        let session = read_session(log.path()).unwrap();
        assert_eq!(session.records.len(), 3);
        assert_eq!(session.records[2].event, typed("a bit to the left"));
    }

    #[test]
    fn a_cut_off_last_line_is_ignored_and_reported() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = SessionLog::create(dir.path(), info()).unwrap();
        log.append(typed("closer to the bottle")).unwrap();
        let path = log.path().to_owned();
        drop(log);
        let mut file = std::fs::OpenOptions::new().append(true).open(&path).unwrap();
        file.write_all(br#"{"t_ms":900,"wall":"2026-05-04T09:3"#).unwrap();

        let session = read_session(&path).unwrap();
        assert_eq!(session.records.len(), 3);
        assert_eq!(session.truncated_tail, Some(TruncatedTail { line: 4, bytes: 35 }));
    }

    #[test]
    fn a_garbled_line_before_the_last_is_an_error_naming_file_and_line() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = SessionLog::create(dir.path(), info()).unwrap();
        let path = log.path().to_owned();
        std::fs::OpenOptions::new().append(true).open(&path).unwrap().write_all(b"not json\n").unwrap();
        log.append(typed("further from the phone")).unwrap();

        let error = read_session(&path).unwrap_err();
        assert!(matches!(error, SessionLogError::Parse { line: 3, .. }), "{error}");
        assert!(error.to_string().contains(&path.display().to_string()), "{error}");
    }

    #[test]
    fn a_log_that_does_not_start_with_session_start_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("headless.jsonl");
        std::fs::write(
            &path,
            "{\"t_ms\":0,\"wall\":\"2026-05-04T09:30:00.000Z\",\"participant\":\"P1\",\"interface\":\"nl\",\"trial\":1,\"event\":\"undo\"}\n",
        )
        .unwrap();
        assert_eq!(
            read_session(&path).unwrap_err(),
            SessionLogError::MissingStart { path: path.display().to_string(), found: "undo" }
        );
    }

    #[test]
    fn an_empty_log_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("empty.jsonl");
        std::fs::write(&path, "").unwrap();
        assert_eq!(read_session(&path).unwrap_err(), SessionLogError::Empty { path: path.display().to_string() });
    }

    #[test]
    fn a_record_of_another_participant_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let log = SessionLog::create(dir.path(), info()).unwrap();
        let path = log.path().to_owned();
        let foreign = "{\"t_ms\":5,\"wall\":\"2026-05-04T09:30:00.005Z\",\"participant\":\"P08\",\"interface\":\"nl\",\"trial\":1,\"event\":\"redo\"}\n";
        std::fs::OpenOptions::new().append(true).open(&path).unwrap().write_all(foreign.as_bytes()).unwrap();
        let error = read_session(&path).unwrap_err();
        assert!(
            matches!(&error, SessionLogError::Inconsistent { line: 3, field: "participant", found, .. } if found == "P08"),
            "{error}"
        );
    }

    #[test]
    fn a_participant_id_that_is_not_a_file_name_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let error = SessionLog::create(dir.path(), SessionInfo { participant: "../P1".into(), ..info() }).unwrap_err();
        assert_eq!(error, SessionLogError::InvalidParticipant { participant: "../P1".into() });
    }

    #[test]
    fn events_the_log_writes_itself_are_refused_by_append() {
        let dir = tempfile::tempdir().unwrap();
        let mut log = SessionLog::create(dir.path(), info()).unwrap();
        assert_eq!(log.append(Event::TrialStart).unwrap_err(), SessionLogError::ReservedEvent { tag: "trial_start" });
    }
}
