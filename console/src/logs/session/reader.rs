//! Reading a session log back, tolerating the half-written last line a crash can leave.

use std::path::{Path, PathBuf};

use super::SessionLogError;
use super::event::{Event, Interface, Record};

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
}

/// A last line that a crash cut off while it was being written.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TruncatedTail {
    /// Its line number, from 1.
    pub line: usize,
    /// How many bytes of it were written.
    pub bytes: usize,
}

/// Reads and checks the session log at `path`.
///
/// Every line must be one JSON [`Record`], except that a last line without a final newline that
/// does not parse is taken for a write cut short by a crash: it is ignored and reported in
/// [`SessionFile::truncated_tail`]. The first record must be a `session_start`, and every record
/// must name the same participant and interface.
pub fn read_session(path: &Path) -> Result<SessionFile, SessionLogError> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path)
        .map_err(|error| SessionLogError::Read { path: shown.clone(), reason: error.to_string() })?;
    let mut records = Vec::new();
    let mut truncated_tail = None;
    let mut lines = bytes.split(|&byte| byte == b'\n').enumerate().peekable();
    while let Some((index, line)) = lines.next() {
        let is_last = lines.peek().is_none();
        if is_last && line.is_empty() {
            break;
        }
        match serde_json::from_slice::<Record>(line) {
            Ok(record) => records.push(record),
            Err(_) if is_last => truncated_tail = Some(TruncatedTail { line: index + 1, bytes: line.len() }),
            Err(error) => {
                return Err(SessionLogError::Parse { path: shown, line: index + 1, reason: error.to_string() });
            }
        }
    }
    let Some(first) = records.first() else {
        return Err(SessionLogError::Empty { path: shown });
    };
    let Event::SessionStart { scene, .. } = &first.event else {
        return Err(SessionLogError::MissingStart { path: shown, found: first.event.tag() });
    };
    let (participant, interface, scene) = (first.participant.clone(), first.interface, scene.clone());
    for (index, record) in records.iter().enumerate() {
        if record.participant != participant {
            return Err(SessionLogError::Inconsistent {
                path: shown,
                line: index + 1,
                field: "participant",
                expected: participant,
                found: record.participant.clone(),
            });
        }
        if record.interface != interface {
            return Err(SessionLogError::Inconsistent {
                path: shown,
                line: index + 1,
                field: "interface",
                expected: interface.to_string(),
                found: record.interface.to_string(),
            });
        }
    }
    Ok(SessionFile { path: path.to_owned(), participant, interface, scene, records, truncated_tail })
}
