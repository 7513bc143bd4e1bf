//! Reading a session log back, tolerating the half-written last line a crash can leave.

#[cfg(test)]
mod fuzz;

use std::path::{Path, PathBuf};

use reshaper::limits::read_bytes;

use super::SessionLogError;
use super::event::{Event, Interface, Record};

/// The largest session log read (bytes): 64 MiB, thousands of proposals (the committed logs of
/// three trials are 5 KB).
pub const MAX_SESSION_BYTES: u64 = 64 << 20;
/// The longest line of a session log (bytes): 1 MiB, ten times a proposal of two 1,000-waypoint
/// paths.
pub const MAX_LINE_BYTES: usize = 1 << 20;

/// A session log read back.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionFile {
    /// The file it came from.
    pub path: PathBuf,
    /// The participant, from the `session_start` record (every record agrees).
    pub participant: String,
    /// The interface, from the `session_start` record (every record agrees).
    pub interface: Interface,
    /// The scene's name, from the `session_start` record.
    pub scene: String,
    /// Every complete record, in file order; the first is the `session_start`.
    pub records: Vec<Record>,
    /// A last line that was cut off (no final newline and not valid JSON), if any: it was ignored.
    pub truncated_tail: Option<TruncatedTail>,
    /// Lines left out under [`BadLines::Skip`]: not a record, or a record of another participant
    /// or interface.
    pub skipped_lines: Vec<SkippedLine>,
}

/// What to do with a line that is not a valid record of the log.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BadLines {
    /// Refuse the whole log, naming the line.
    Fail,
    /// Leave the line out and report it in [`SessionFile::skipped_lines`].
    Skip,
}

/// A line left out of a log under [`BadLines::Skip`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SkippedLine {
    /// Its line number, from 1.
    pub line: usize,
    /// Why it was left out.
    pub reason: String,
}

/// A last line that a crash cut off while it was being written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TruncatedTail {
    /// Its line number, from 1.
    pub line: usize,
    /// How many bytes of it were written.
    pub bytes: usize,
}

/// Reads and checks the session log at `path`, refusing it at its first bad line.
///
/// Every line must be one JSON [`Record`] of at most [`MAX_LINE_BYTES`], except that a last line
/// without a final newline that does not parse is taken for a write cut short by a crash: it is
/// ignored and reported in [`SessionFile::truncated_tail`]. The first record must be a
/// `session_start`, and every record must name the same participant and interface. Only a regular
/// file of at most [`MAX_SESSION_BYTES`] is read.
pub fn read_session(path: &Path) -> Result<SessionFile, SessionLogError> {
    read_session_with(path, BadLines::Fail)
}

/// Reads the session log at `path` as [`read_session`] does, doing with each bad line what `bad`
/// says; the log itself must still be readable and start with its `session_start`.
pub fn read_session_with(path: &Path, bad: BadLines) -> Result<SessionFile, SessionLogError> {
    let shown = path.display().to_string();
    let bytes = read_bytes(path, MAX_SESSION_BYTES)
        .map_err(|error| SessionLogError::Read { path: shown.clone(), reason: error.to_string() })?;
    let mut records = Vec::new();
    let (mut truncated_tail, mut skipped_lines) = (None, Vec::new());
    let mut refuse = |line: usize, reason: String| match bad {
        BadLines::Fail => Err(SessionLogError::Parse { path: shown.clone(), line, reason }),
        BadLines::Skip => {
            skipped_lines.push(SkippedLine { line, reason });
            Ok(())
        }
    };
    let mut lines = bytes.split(|&byte| byte == b'\n').enumerate().peekable();
    while let Some((index, line)) = lines.next() {
        let is_last = lines.peek().is_none();
        if is_last && line.is_empty() {
            break;
        }
        if line.len() > MAX_LINE_BYTES {
            refuse(
                index + 1,
                format!("the line is {} bytes long; lines over {MAX_LINE_BYTES} bytes are refused", line.len()),
            )?;
            continue;
        }
        match serde_json::from_slice::<Record>(line) {
            Ok(record) => records.push((index + 1, record)),
            Err(_) if is_last => truncated_tail = Some(TruncatedTail { line: index + 1, bytes: line.len() }),
            Err(error) => refuse(index + 1, error.to_string())?,
        }
    }
    let Some((_, first)) = records.first() else {
        return Err(SessionLogError::Empty { path: shown });
    };
    let Event::SessionStart { scene, .. } = &first.event else {
        return Err(SessionLogError::MissingStart { path: shown, found: first.event.tag() });
    };
    let (participant, interface, scene) = (first.participant.clone(), first.interface, scene.clone());
    let mut kept = Vec::with_capacity(records.len());
    for (line, record) in records {
        let differs = if record.participant != participant {
            Some(("participant", participant.clone(), record.participant.clone()))
        } else if record.interface != interface {
            Some(("interface", interface.to_string(), record.interface.to_string()))
        } else {
            None
        };
        match differs {
            None => kept.push(record),
            Some((field, expected, found)) if bad == BadLines::Skip => {
                skipped_lines.push(SkippedLine { line, reason: format!("{field} is '{found}', not '{expected}'") });
            }
            Some((field, expected, found)) => {
                return Err(SessionLogError::Inconsistent { path: shown, line, field, expected, found });
            }
        }
    }
    Ok(SessionFile {
        path: path.to_owned(),
        participant,
        interface,
        scene,
        records: kept,
        truncated_tail,
        skipped_lines,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_line_over_the_limit_is_refused_naming_its_number_before_it_is_parsed() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("long.jsonl");
        let start = r#"{"t_ms":0,"wall":"2026-05-04T09:00:00.000Z","participant":"P1","interface":"nl","trial":1,"event":"session_start","scene":"s","tool_version":"0"}"#;
        std::fs::write(&path, format!("{start}\n{}\n", "x".repeat(MAX_LINE_BYTES + 1))).unwrap();
        let error = read_session(&path).unwrap_err().to_string();
        assert!(error.contains("line 2") && error.contains("lines over 1048576 bytes are refused"), "{error}");
    }

    #[test]
    fn a_device_is_refused_as_a_session_log() {
        let error = read_session(Path::new("/dev/zero")).unwrap_err().to_string();
        assert!(error.ends_with("it is a character device, not a regular file"), "{error}");
    }
}
