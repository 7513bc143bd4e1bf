//! Sessions a crash cut short, mended on the next start. The session log loses nothing (every
//! line is written whole and flushed); the Rerun recording loses its footer, which the stock
//! `rerun rrd verify` requires. Before a new session starts in a directory, every recording there
//! whose session log has no `session_end` is read back up to its last whole message and written
//! again whole, footer included. A session still running in the same directory (its console
//! holds its log's lock) is left alone.

use std::fs::File;
use std::io::{BufReader, Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};

use re_log_encoding::{DecoderApp, Encoder};

/// How much of a log's end is read to find its `session_end` (the record is under 300 bytes).
const TAIL_BYTES: u64 = 4096;

/// Why a recording could not be mended.
#[derive(Debug, thiserror::Error)]
pub enum RepairError {
    /// The recording could not be read or written.
    #[error("{path}: {reason}")]
    Io {
        /// The recording.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The recording's messages could not be encoded again.
    #[error("{path}: cannot encode the recording again: {reason}")]
    Encode {
        /// The recording.
        path: String,
        /// The encoder's reason.
        reason: String,
    },
}

/// One recording that was mended.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Repaired {
    /// The recording, now whole.
    pub recording: PathBuf,
    /// Messages kept (everything before the cut).
    pub messages: usize,
}

/// Mends the recording of every session in `dir` that did not end (see the module docs); a
/// directory that does not exist yet has nothing to mend.
pub fn repair_crashed_sessions(dir: &Path) -> Result<Vec<Repaired>, RepairError> {
    let Ok(entries) = std::fs::read_dir(dir) else { return Ok(Vec::new()) };
    let mut repaired = Vec::new();
    for log in entries.filter_map(Result::ok).map(|entry| entry.path()) {
        let recording = log.with_extension("rrd");
        if log.extension().is_some_and(|extension| extension == "jsonl") && recording.is_file() && cut_short(&log) {
            repaired.push(repair(&recording)?);
        }
    }
    Ok(repaired)
}

/// Whether the session of the log at `path` was cut short: no console holds its lock (it is not
/// live) and its last line is not the `session_end` record.
fn cut_short(path: &Path) -> bool {
    let Ok(mut file) = File::open(path) else { return false };
    if file.try_lock_shared().is_err() {
        return false;
    }
    let length = file.metadata().map_or(0, |metadata| metadata.len());
    let mut tail = Vec::new();
    let start = length.saturating_sub(TAIL_BYTES);
    if file.seek(SeekFrom::Start(start)).and_then(|_| file.read_to_end(&mut tail)).is_err() {
        return false;
    }
    let last = String::from_utf8_lossy(&tail).trim_end().lines().last().map(str::to_owned);
    !last.is_some_and(|line| line.contains("\"event\":\"session_end\""))
}

/// Reads the recording at `path` up to its last whole message and writes it again whole.
pub fn repair(path: &Path) -> Result<Repaired, RepairError> {
    let io = |error: std::io::Error| RepairError::Io { path: path.display().to_string(), reason: error.to_string() };
    let encode = |reason: String| RepairError::Encode { path: path.display().to_string(), reason };
    let file = File::open(path).map_err(io)?;
    let mut encoder = Encoder::local().map_err(|error| encode(error.to_string()))?;
    let mut messages = 0;
    // A crash cuts the file mid-message: decoding stops there, and what came before is kept.
    for message in DecoderApp::decode_lazy(BufReader::new(file)).map_while(Result::ok) {
        encoder.append(&message).map_err(|error| encode(error.to_string()))?;
        messages += 1;
    }
    encoder.finish().map_err(|error| encode(error.to_string()))?;
    let bytes = encoder.into_inner().map_err(|error| encode(error.to_string()))?;
    let mended = path.with_extension("rrd.mended");
    std::fs::write(&mended, bytes).map_err(io)?;
    std::fs::rename(&mended, path).map_err(io)?;
    Ok(Repaired { recording: path.to_owned(), messages })
}
