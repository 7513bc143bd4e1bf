//! The recordings set (`recordings/manifest.toml`) and accuracy figures on it: word error rate
//! and how often the command's target object is recovered.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use crate::SpeechError;
use crate::scene::{COMMAND_WORDS, DIRECTION_WORDS, edit_distance, words};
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
    /// Noise mixed in: "none", "pink", "white", "brown" or "hum" (a fan/motor-like buzz).
    pub noise: String,
    /// Signal-to-noise ratio of the noise in dB (the tuning set's 20 dB when not given).
    pub snr_db: Option<f32>,
    /// The file's sample rate in Hz (16 kHz when not given).
    pub sample_rate: Option<u32>,
    /// The file's channel count (1 when not given).
    pub channels: Option<u16>,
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
    /// The transcript's confidence (0 when nothing was heard).
    pub confidence: f32,
    /// Whether the console would ask the operator to confirm it (always when nothing was heard).
    pub needs_confirmation: bool,
    /// Whether the transcript is a wrong command ([`is_wrong_command`]).
    pub wrong_command: bool,
    /// Transcription time in milliseconds.
    pub timing_ms: f64,
}

/// Whether a transcript means another command than `reference`: its target differs, or its
/// command words (verbs, directions, intensities, speeds: [`COMMAND_WORDS`] and
/// [`DIRECTION_WORDS`]) differ from the reference's, in order. Errors in other words ("the", "a",
/// "of") leave the command intact.
pub fn is_wrong_command(reference: &str, transcript: &str, expected: Option<&str>, found: Option<&str>) -> bool {
    let command_words = |text: &str| -> Vec<String> {
        let meaningful =
            |word: &String| COMMAND_WORDS.contains(&word.as_str()) || DIRECTION_WORDS.contains(&word.as_str());
        words(&text.replace('-', " ")).into_iter().filter(meaningful).collect()
    };
    expected != found || command_words(reference) != command_words(transcript)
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
    /// Clips naming a target, and those of them whose target was recovered.
    pub targets_named: usize,
    /// Of [`Evaluation::targets_named`], how many came out with the right target.
    pub targets_recovered: usize,
    /// Clips without a target (direction and speed commands) that were given one.
    pub untargeted_given_a_target: usize,
    /// Clips whose transcript is a wrong command ([`is_wrong_command`]).
    pub wrong_commands: usize,
    /// Wrong commands confident enough to be reshaped without the operator's confirmation (the
    /// goal is none).
    pub confident_wrong_commands: usize,
    /// Clips the operator would be asked to confirm.
    pub confirmations_asked: usize,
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
        let transcript = match transcriber.transcribe(&samples, set.labels(&clip.scene)) {
            Ok(transcript) => Some(transcript),
            Err(SpeechError::NoSpeech) => None,
            Err(other) => return Err(other),
        };
        clips.push(outcome(clip, transcript));
    }
    let total_words: usize = set.clips.iter().map(|clip| words(&clip.text).len()).sum();
    let total_errors: usize = clips.iter().map(|clip| clip.word_errors).sum();
    let correct_targets = clips.iter().filter(|clip| clip.found_target == clip.expected_target).count();
    let count = clips.len().max(1) as f64;
    let named: Vec<&ClipOutcome> = clips.iter().filter(|clip| clip.expected_target.is_some()).collect();
    let count_where = |keep: fn(&ClipOutcome) -> bool| clips.iter().filter(|clip| keep(clip)).count();
    Ok(Evaluation {
        options,
        word_error_rate: total_errors as f64 / total_words.max(1) as f64,
        target_accuracy: correct_targets as f64 / count,
        targets_named: named.len(),
        targets_recovered: named.iter().filter(|clip| clip.found_target == clip.expected_target).count(),
        untargeted_given_a_target: count_where(|clip| clip.expected_target.is_none() && clip.found_target.is_some()),
        wrong_commands: count_where(|clip| clip.wrong_command),
        confident_wrong_commands: count_where(|clip| clip.wrong_command && !clip.needs_confirmation),
        confirmations_asked: count_where(|clip| clip.needs_confirmation),
        mean_timing_ms: clips.iter().map(|clip| clip.timing_ms).sum::<f64>() / count,
        clips,
    })
}

/// The outcome of `clip` transcribed as `transcript` (`None`: nothing was heard, every word an
/// error, and the console would ask again).
fn outcome(clip: &Clip, transcript: Option<crate::Transcript>) -> ClipOutcome {
    let (text, heard, found_target, confidence, needs_confirmation, timing_ms) = match transcript {
        Some(transcript) => (
            transcript.text,
            transcript.heard,
            transcript.target,
            transcript.confidence,
            transcript.needs_confirmation,
            transcript.timing_ms,
        ),
        None => (String::new(), String::new(), None, 0.0, true, 0.0),
    };
    let (word_errors, _) = word_errors(&clip.text, &text);
    let wrong_command = is_wrong_command(&clip.text, &text, clip.target.as_deref(), found_target.as_deref());
    ClipOutcome {
        file: clip.file.clone(),
        reference: clip.text.clone(),
        text,
        heard,
        word_errors,
        expected_target: clip.target.clone(),
        found_target,
        confidence,
        needs_confirmation,
        wrong_command,
        timing_ms,
    }
}

/// The confirmation threshold `clips` call for: just above the most confident wrong command's
/// confidence (so every wrong command asks), or 0 when none is wrong. Run it on the tuning set
/// only; the held-out set measures the result.
pub fn calibrate_threshold(clips: &[ClipOutcome]) -> f32 {
    let most_confident_wrong =
        clips.iter().filter(|clip| clip.wrong_command).map(|clip| clip.confidence).reduce(f32::max);
    most_confident_wrong.map_or(0.0, f32::next_up)
}
