//! The store's manifest: what it holds, where, and every file's sha256.

use std::fs;
use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::StoreError;

/// Where an entry came from.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EntryKind {
    /// Files unpacked from a pinned wheel; `path` is a directory.
    Wheel,
    /// One file built by sayshape from other entries; `path` is the file.
    Derived,
}

/// One model (or derived file) the store holds.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct ManifestEntry {
    /// The entry's id.
    pub id: String,
    /// Wheel or derived.
    pub kind: EntryKind,
    /// The pip requirement, or who built it.
    pub source: String,
    /// The sha256 of the wheel (or of the derived file).
    pub source_sha256: String,
    /// The directory (wheel) or file (derived) on disk.
    pub path: PathBuf,
    /// Each file's name (relative to `path` for wheels) and sha256.
    pub files: Vec<(String, String)>,
}

/// All entries, stored as `manifest.json` at the store root.
#[derive(Debug, Clone, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct Manifest {
    entries: Vec<ManifestEntry>,
}

impl Manifest {
    /// Reads the manifest at `path`; a missing file is an empty manifest.
    pub fn load(path: &Path) -> Result<Manifest, StoreError> {
        match fs::read_to_string(path) {
            Ok(text) => serde_json::from_str(&text)
                .map_err(|error| StoreError::BadManifest { path: path.to_owned(), reason: error.to_string() }),
            Err(error) if error.kind() == std::io::ErrorKind::NotFound => Ok(Manifest::default()),
            Err(error) => Err(StoreError::BadManifest { path: path.to_owned(), reason: error.to_string() }),
        }
    }

    /// Writes the manifest atomically (temporary file, then rename).
    pub fn save(&self, path: &Path) -> Result<(), StoreError> {
        let text = serde_json::to_string_pretty(self)
            .map_err(|error| StoreError::BadManifest { path: path.to_owned(), reason: error.to_string() })?;
        let partial = path.with_extension("json.partial");
        fs::write(&partial, text).map_err(|e| StoreError::from_io(&partial, e))?;
        fs::rename(&partial, path).map_err(|e| StoreError::from_io(path, e))
    }

    /// The entry with this id.
    pub fn get(&self, id: &str) -> Option<&ManifestEntry> {
        self.entries.iter().find(|entry| entry.id == id)
    }

    /// Adds `entry`, replacing any entry with the same id.
    pub fn insert(&mut self, entry: ManifestEntry) {
        self.entries.retain(|existing| existing.id != entry.id);
        self.entries.push(entry);
    }

    /// Removes and returns the entry with this id.
    pub fn remove(&mut self, id: &str) -> Option<ManifestEntry> {
        let index = self.entries.iter().position(|entry| entry.id == id)?;
        Some(self.entries.remove(index))
    }

    /// Every entry, in insertion order.
    pub fn entries(&self) -> &[ManifestEntry] {
        &self.entries
    }
}
