//! The append-only writer of one session's log.

use std::fs::{File, OpenOptions};
use std::io::{ErrorKind, Write};
use std::path::{Path, PathBuf};
use std::time::{Instant, SystemTime};

use chrono::{DateTime, SecondsFormat, Utc};

use super::SessionLogError;
use super::event::{Event, Interface, Record};

/// Who and what a new session is for.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionInfo {
    /// The participant's id: letters, digits, `-` and `_` (it becomes part of the file name).
    pub participant: String,
    /// The interface under test.
    pub interface: Interface,
    /// The first trial's number.
    pub first_trial: u32,
    /// The scene's name.
    pub scene: String,
}

/// An open session log: every [`append`](SessionLog::append) writes one whole JSON line. The file
/// is locked (an advisory, exclusive lock) while the log is open.
///
/// Each line goes to the file in a single `write` call, so a crash of the console loses nothing
/// that was appended. The file is also synced to disk after the session start, every outcome,
/// every trial mark and the session end, so a power loss loses at most the events since the last
/// of those.
#[derive(Debug)]
pub struct SessionLog {
    file: File,
    path: PathBuf,
    started: Instant,
    participant: String,
    interface: Interface,
    trial: u32,
}

impl SessionLog {
    /// Creates `DIR/<participant>_<interface>_<UTC time>.jsonl` (with `-2`, `-3`… if that name is
    /// taken), creating `DIR` if needed, and writes the `session_start` and first `trial_start`
    /// records.
    pub fn create(dir: &Path, info: SessionInfo) -> Result<SessionLog, SessionLogError> {
        validate_participant(&info.participant)?;
        std::fs::create_dir_all(dir)
            .map_err(|error| SessionLogError::Create { path: dir.display().to_string(), reason: error.to_string() })?;
        let stem = format!("{}_{}_{}", info.participant, info.interface, Utc::now().format("%Y%m%dT%H%M%SZ"));
        let (file, path) = create_unique(dir, &stem)?;
        // Held while the session runs: the next session in this directory leaves a log it cannot
        // lock alone, since its session is still live (see `logs::repair`).
        file.try_lock().map_err(|error| SessionLogError::Create {
            path: path.display().to_string(),
            reason: format!("cannot lock the new log: {error}"),
        })?;
        let session_id = session_id(&path);
        let mut log = SessionLog {
            file,
            path,
            started: Instant::now(),
            participant: info.participant,
            interface: info.interface,
            trial: info.first_trial,
        };
        log.write(Event::SessionStart {
            scene: info.scene,
            tool_version: env!("CARGO_PKG_VERSION").to_owned(),
            session_id: Some(session_id),
        })?;
        log.write(Event::TrialStart)?;
        Ok(log)
    }

    /// The log file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Where this session's Rerun recording belongs: the log's path with the extension `.rrd`.
    pub fn recording_path(&self) -> PathBuf {
        self.path.with_extension("rrd")
    }

    /// The current trial's number.
    pub fn trial(&self) -> u32 {
        self.trial
    }

    /// Appends one event and returns the record written (to pass on to the Rerun recorder).
    ///
    /// `session_start`, `trial_start` and `session_end` are written by [`create`](Self::create),
    /// [`start_trial`](Self::start_trial) and [`finish`](Self::finish) and refused here.
    pub fn append(&mut self, event: Event) -> Result<Record, SessionLogError> {
        match event {
            Event::SessionStart { .. } | Event::TrialStart | Event::SessionEnd => {
                Err(SessionLogError::ReservedEvent { tag: event.tag() })
            }
            event => self.write(event),
        }
    }

    /// Starts trial `trial`: later records carry its number.
    pub fn start_trial(&mut self, trial: u32) -> Result<Record, SessionLogError> {
        self.trial = trial;
        self.write(Event::TrialStart)
    }

    /// Writes the `session_end` record and closes the log.
    pub fn finish(mut self) -> Result<Record, SessionLogError> {
        self.write(Event::SessionEnd)
    }

    fn write(&mut self, event: Event) -> Result<Record, SessionLogError> {
        let durable = matches!(
            event,
            Event::SessionStart { .. } | Event::Outcome { .. } | Event::TrialMarked { .. } | Event::SessionEnd
        );
        let record = Record {
            t_ms: u64::try_from(self.started.elapsed().as_millis()).unwrap_or(u64::MAX),
            wall: wall_clock_now(),
            participant: self.participant.clone(),
            interface: self.interface,
            trial: self.trial,
            event,
        };
        let mut line = serde_json::to_vec(&record).map_err(|error| self.write_error(error.to_string()))?;
        line.push(b'\n');
        self.file.write_all(&line).map_err(|error| self.write_error(error.to_string()))?;
        if durable {
            self.file.sync_data().map_err(|error| self.write_error(error.to_string()))?;
        }
        Ok(record)
    }

    fn write_error(&self, reason: String) -> SessionLogError {
        SessionLogError::Write { path: self.path.display().to_string(), reason }
    }
}

/// A new session's id: its log's file stem, this process and the clock's nanoseconds, so no two
/// sessions share one (a copied log keeps it).
fn session_id(path: &Path) -> String {
    let stem = path.file_stem().map(|stem| stem.to_string_lossy().into_owned()).unwrap_or_default();
    let nanos = SystemTime::now().duration_since(SystemTime::UNIX_EPOCH).map_or(0, |since| since.subsec_nanos());
    format!("{stem}-{}-{nanos:09}", std::process::id())
}

/// The wall-clock time now, RFC 3339 in UTC with milliseconds.
fn wall_clock_now() -> String {
    DateTime::<Utc>::from(SystemTime::now()).to_rfc3339_opts(SecondsFormat::Millis, true)
}

fn validate_participant(participant: &str) -> Result<(), SessionLogError> {
    let allowed = |c: char| c.is_ascii_alphanumeric() || c == '-' || c == '_';
    if participant.is_empty() || participant.len() > 64 || !participant.chars().all(allowed) {
        return Err(SessionLogError::InvalidParticipant { participant: participant.to_owned() });
    }
    Ok(())
}

/// Creates `DIR/STEM.jsonl`, or `DIR/STEM-2.jsonl` and so on when the name is taken.
fn create_unique(dir: &Path, stem: &str) -> Result<(File, PathBuf), SessionLogError> {
    for attempt in 1..=1000 {
        let name = if attempt == 1 { format!("{stem}.jsonl") } else { format!("{stem}-{attempt}.jsonl") };
        let path = dir.join(name);
        match OpenOptions::new().append(true).create_new(true).open(&path) {
            Ok(file) => return Ok((file, path)),
            Err(error) if error.kind() == ErrorKind::AlreadyExists => continue,
            Err(error) => {
                return Err(SessionLogError::Create { path: path.display().to_string(), reason: error.to_string() });
            }
        }
    }
    Err(SessionLogError::Create {
        path: dir.join(format!("{stem}.jsonl")).display().to_string(),
        reason: "1000 session logs with this name already exist".into(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_taken_log_name_gets_a_numbered_suffix() {
        let dir = tempfile::tempdir().unwrap();
        let (_, first) = create_unique(dir.path(), "P07_nl_20260504T093000Z").unwrap();
        let (_, second) = create_unique(dir.path(), "P07_nl_20260504T093000Z").unwrap();
        assert_eq!(first.file_name().unwrap(), "P07_nl_20260504T093000Z.jsonl");
        assert_eq!(second.file_name().unwrap(), "P07_nl_20260504T093000Z-2.jsonl");
    }

    #[test]
    fn the_recording_sits_next_to_the_log() {
        let dir = tempfile::tempdir().unwrap();
        let info = SessionInfo {
            participant: "P07".into(),
            interface: Interface::Draw,
            first_trial: 3,
            scene: "bartender".into(),
        };
        let log = SessionLog::create(dir.path(), info).unwrap();
        assert_eq!(log.recording_path(), log.path().with_extension("rrd"));
        assert!(log.path().file_name().unwrap().to_str().unwrap().starts_with("P07_draw_"));
        assert_eq!(log.trial(), 3);
    }
}
