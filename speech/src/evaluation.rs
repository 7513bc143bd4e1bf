//! The recordings set (`recordings/manifest.toml`) and accuracy figures on it: word error rate
//! and how often the command's target object is recovered.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::SpeechError;
use crate::scene::{edit_distance, words};
use crate::transcriber::{Transcriber, TranscriberOptions};

/// A scene of the recordings set: its name and object labels.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct SceneLabels {
    /// Scene name referred to by clips.
    pub name: String,
    /// Object labels of the scene.
    pub objects: Vec<String>,
}

/// One spoken command of the recordings set.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct Clip {
    /// WAV file name, relative to the manifest's directory.
    pub file: PathBuf,
    /// Name of the scene the command is spoken in.
    pub scene: String,
    /// What was said.
    pub text: String,
    /// The scene object the command refers to, if any.
    pub target: Option<String>,
    /// espeak-ng voice.
    pub voice: String,
    /// Speaking rate.
    pub words_per_minute: u32,
    /// Noise mixed in at 20 dB SNR: "none", "pink" or "white".
    pub noise: String,
}

/// The recordings set: scenes and clips, with the directory the clips are in.
#[derive(Debug, Clone, PartialEq, Deserialize, Serialize)]
pub struct RecordingSet {
    /// Directory holding the manifest and the WAV files.
    #[serde(skip)]
    pub directory: PathBuf,
    /// The scenes.
    #[serde(rename = "scene")]
    pub scenes: Vec<SceneLabels>,
    /// The clips.
    #[serde(rename = "clip")]
    pub clips: Vec<Clip>,
}

impl RecordingSet {
    /// Reads `directory/manifest.toml` and checks that every clip names a known scene and a target
    /// among that scene's objects.
    pub fn load(directory: &Path) -> Result<Self, SpeechError> {
        let path = directory.join("manifest.toml");
        let text = std::fs::read_to_string(&path).map_err(|source| SpeechError::io(&path, source))?;
        let mut set: RecordingSet = toml::from_str(&text)
            .map_err(|error| SpeechError::Manifest { path: path.clone(), detail: error.to_string() })?;
        set.directory = directory.to_path_buf();
        for clip in &set.clips {
            let scene =
                set.scenes.iter().find(|scene| scene.name == clip.scene).ok_or_else(|| SpeechError::Manifest {
                    path: path.clone(),
                    detail: format!("clip {} names unknown scene {:?}", clip.file.display(), clip.scene),
                })?;
            if let Some(target) = &clip.target
                && !scene.objects.contains(target)
            {
                return Err(SpeechError::Manifest {
                    path: path.clone(),
                    detail: format!(
                        "clip {} targets {target:?}, not an object of {:?}",
                        clip.file.display(),
                        scene.name
                    ),
                });
            }
        }
        Ok(set)
    }

    /// The object labels of scene `name` (empty for an unknown scene).
    pub fn labels(&self, name: &str) -> &[String] {
        self.scenes.iter().find(|scene| scene.name == name).map(|scene| scene.objects.as_slice()).unwrap_or(&[])
    }

    /// Full path of `clip`'s WAV file.
    pub fn path(&self, clip: &Clip) -> PathBuf {
        self.directory.join(&clip.file)
    }
}

/// Word-level edit distance between `reference` and `hypothesis` after normalisation (lower case,
/// punctuation dropped, hyphens split), and the number of reference words.
pub fn word_errors(reference: &str, hypothesis: &str) -> (usize, usize) {
    let normalise = |text: &str| words(&text.replace('-', " "));
    let (reference, hypothesis) = (normalise(reference), normalise(hypothesis));
    (edit_distance(&reference, &hypothesis), reference.len())
}

/// The outcome for one clip.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClipOutcome {
    /// The clip's file.
    pub file: PathBuf,
    /// The reference text.
    pub reference: String,
    /// The transcript after corrections (empty when whisper heard nothing).
    pub text: String,
    /// What whisper heard.
    pub heard: String,
    /// Word errors against the reference.
    pub word_errors: usize,
    /// Reference target.
    pub expected_target: Option<String>,
    /// Target found in the transcript.
    pub found_target: Option<String>,
    /// Transcription time in milliseconds.
    pub timing_ms: f64,
}

/// Accuracy of one transcriber configuration on the recordings set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Evaluation {
    /// The configuration.
    pub options: TranscriberOptions,
    /// Word errors over reference words, all clips together.
    pub word_error_rate: f64,
    /// Fraction of clips whose target (or absence of one) was recovered.
    pub target_accuracy: f64,
    /// Mean transcription time per clip in milliseconds.
    pub mean_timing_ms: f64,
    /// Per-clip outcomes.
    pub clips: Vec<ClipOutcome>,
}

/// Transcribes every clip of `set` with `options` (each clip against its scene's labels) and
/// scores the results. A clip where nothing was heard counts all its words as errors.
pub fn evaluate(
    transcriber: &mut Transcriber,
    set: &RecordingSet,
    options: TranscriberOptions,
) -> Result<Evaluation, SpeechError> {
    transcriber.set_options(options.clone());
    let mut clips = Vec::with_capacity(set.clips.len());
    for clip in &set.clips {
        let samples = crate::audio::load_wav(&set.path(clip))?;
        let (text, heard, found_target, timing_ms) = match transcriber.transcribe(&samples, set.labels(&clip.scene)) {
            Ok(transcript) => (transcript.text, transcript.heard, transcript.target, transcript.timing_ms),
            Err(SpeechError::NoSpeech) => (String::new(), String::new(), None, 0.0),
            Err(other) => return Err(other),
        };
        let (word_errors, _) = word_errors(&clip.text, &text);
        clips.push(ClipOutcome {
            file: clip.file.clone(),
            reference: clip.text.clone(),
            text,
            heard,
            word_errors,
            expected_target: clip.target.clone(),
            found_target,
            timing_ms,
        });
    }
    let total_words: usize = set.clips.iter().map(|clip| words(&clip.text).len()).sum();
    let total_errors: usize = clips.iter().map(|clip| clip.word_errors).sum();
    let correct_targets = clips.iter().filter(|clip| clip.found_target == clip.expected_target).count();
    let count = clips.len().max(1) as f64;
    Ok(Evaluation {
        options,
        word_error_rate: total_errors as f64 / total_words.max(1) as f64,
        target_accuracy: correct_targets as f64 / count,
        mean_timing_ms: clips.iter().map(|clip| clip.timing_ms).sum::<f64>() / count,
        clips,
    })
}
