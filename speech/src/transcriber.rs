//! Whisper transcription of short spoken commands, aware of the command vocabulary and the scene.

use std::ops::Range;
use std::path::Path;
use std::time::Instant;

use whisper_rs::{FullParams, SamplingStrategy, WhisperContext, WhisperContextParameters, WhisperState};

use crate::SpeechError;
use crate::audio::{WHISPER_SAMPLE_RATE, trim_silence};
use crate::confidence::{
    CONFIDENCE_THRESHOLD, DecodedToken, WordConfidence, command_reading, transcript_confidence, word_confidences,
    word_probabilities,
};
use crate::frontend::FrontEnd;
use crate::ggml::{GgmlHeader, inspect_ggml};
use crate::scene::{ObjectMatch, apply_replacements, capitalise, find_misheard_verbs, find_object, initial_prompt};

/// Longest speech accepted, in seconds: one whisper window. Longer speech is refused, not split:
/// a spoken command is a sentence, and a long recording is almost always a mistake.
pub const MAX_SPEECH_SECONDS: u32 = 30;

/// Encoder positions per second of audio (1500 for 30 s).
const POSITIONS_PER_SECOND: f32 = 50.0;

/// whisper.cpp returns nothing for input under one second; shorter speech is padded with silence
/// to this many samples (1.1 s).
const MIN_SAMPLES: usize = 17_600;

/// Decoded tokens allowed per second of speech, on top of [`BASE_TOKENS`]: about twice what a
/// quick speaker needs, so a decoder stuck repeating itself stops early instead of running on to
/// 220 tokens at every fallback temperature.
const TOKENS_PER_SECOND: f32 = 8.0;
/// Decoded tokens allowed for any clip.
const BASE_TOKENS: f32 = 10.0;

/// How much of whisper's 30 s encoder window is computed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum EncoderWindow {
    /// The full 1500-position window, whatever the clip's length (whisper's default).
    Full,
    /// Positions for the clip plus `padding` positions (50 per second), rounded up to a multiple
    /// of 64 (`audio_ctx`).
    FitToClip { padding: u32 },
}

impl EncoderWindow {
    /// The `audio_ctx` for `samples` 16 kHz samples; 0 means the full window.
    fn audio_ctx(self, samples: usize, full: i32) -> i32 {
        match self {
            EncoderWindow::Full => 0,
            EncoderWindow::FitToClip { padding } => {
                let seconds = samples as f32 / WHISPER_SAMPLE_RATE as f32;
                let needed = (seconds * POSITIONS_PER_SECOND).ceil() as i32 + padding as i32;
                let rounded = (needed + 63) / 64 * 64;
                rounded.min(full)
            }
        }
    }
}

/// How whisper picks the next token.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize)]
pub enum Decoding {
    /// The most likely token at each step.
    Greedy,
    /// Beam search keeping `beam_size` hypotheses.
    BeamSearch { beam_size: u32 },
}

/// Which tricks the transcriber uses. [`Default`] is the combination the recordings set supports
/// (`examples/measure.rs`): the window fitted to the clip plus 384 positions (+256 drops "lower"
/// from "go lower near the phone", the full window loops on "go down a bit" and costs ~4× the
/// time), greedy decoding with whisper's temperature fallback (beam search 2–5 was no more
/// accurate and 2–5× slower), both prompts, snapping and verb correction, and the command reading
/// in the confidence. No front end: neither a high-pass filter nor noise subtraction helped both
/// the tuning set and its copies in 10 dB brown noise (`examples/front_end.rs`).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct TranscriberOptions {
    /// Encoder window sizing.
    pub window: EncoderWindow,
    /// Token search.
    pub decoding: Decoding,
    /// Decode again at higher temperatures when the result looks unreliable (whisper's fallback).
    pub temperature_fallback: bool,
    /// Put example commands (directions, intensities, verbs) into the initial prompt.
    pub command_prompt: bool,
    /// Put the scene's object labels into the initial prompt.
    pub scene_prompt: bool,
    /// Replace a misheard object phrase by the nearest scene label.
    pub snap_to_scene: bool,
    /// Replace a sentence's first word by the nearest command verb when it is none
    /// ([`crate::scene::find_misheard_verbs`]).
    pub correct_verbs: bool,
    /// Lower the confidence of a transcript that does not read as a command
    /// ([`crate::UNKNOWN_WORD_FACTOR`]): no word names a motion, or words are outside the command
    /// vocabulary and the scene's labels.
    pub read_as_command: bool,
    /// Extra words of the command vocabulary, lower case: the console passes every word of the
    /// reshaper's command grammar (`reshaper::data::command_words`), so that commands the reshaper
    /// understands ("Avoid the cable reel.") read as commands. They count as known words in the
    /// command reading and, outside [`crate::COURTESY_WORDS`] and the function words,
    /// as motion words; they do not join the decoder prompt.
    pub command_words: Vec<String>,
    /// Filtering before whisper hears the audio (and before silence trimming).
    pub front_end: FrontEnd,
    /// CPU threads for whisper.
    pub threads: usize,
    /// Transcripts less confident than this ask the operator to confirm
    /// ([`Transcript::needs_confirmation`]).
    pub confirm_below: f32,
}

impl Default for TranscriberOptions {
    fn default() -> Self {
        Self {
            window: EncoderWindow::FitToClip { padding: 384 },
            decoding: Decoding::Greedy,
            temperature_fallback: true,
            command_prompt: true,
            scene_prompt: true,
            snap_to_scene: true,
            correct_verbs: true,
            read_as_command: true,
            command_words: Vec::new(),
            front_end: FrontEnd::NONE,
            threads: std::thread::available_parallelism().map(usize::from).unwrap_or(1),
            confirm_below: CONFIDENCE_THRESHOLD,
        }
    }
}

impl TranscriberOptions {
    /// Plain whisper: full window, no prompt, no snapping.
    pub fn plain() -> Self {
        Self {
            window: EncoderWindow::Full,
            command_prompt: false,
            scene_prompt: false,
            snap_to_scene: false,
            correct_verbs: false,
            read_as_command: false,
            front_end: FrontEnd::NONE,
            ..Self::default()
        }
    }
}

/// The [`Correction::label`] of a misheard command verb.
pub const COMMAND_VERB_LABEL: &str = "command verb";

/// A replaced phrase of the transcript.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Correction {
    /// The words whisper produced.
    pub heard: String,
    /// The words that replaced them.
    pub corrected: String,
    /// What the corrected words name: the scene label, or [`COMMAND_VERB_LABEL`] for a
    /// misheard command verb.
    pub label: String,
    /// How close the heard words were to the corrected ones, in [0, 1].
    pub similarity: f32,
}

/// The result of transcribing one command.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct Transcript {
    /// The command text after corrections, starting with a capital letter.
    pub text: String,
    /// What whisper heard, before corrections.
    pub heard: String,
    /// Phrases replaced by scene labels.
    pub corrections: Vec<Correction>,
    /// The scene object the command refers to, if any.
    pub target: Option<String>,
    /// How sure the transcriber is, in [0, 1]: the least confident word's
    /// [`WordConfidence::confidence`], times [`crate::UNKNOWN_WORD_FACTOR`] for each of the
    /// [`Transcript::unknown_words`], and 0 when no word names a motion (with
    /// [`TranscriberOptions::read_as_command`]).
    pub confidence: f32,
    /// Each heard word with its confidence.
    pub words: Vec<WordConfidence>,
    /// Words of the text outside the command vocabulary and the scene's labels.
    pub unknown_words: Vec<String>,
    /// The confidence is below [`TranscriberOptions::confirm_below`]: the operator must confirm,
    /// edit or repeat the command before anything is reshaped.
    pub needs_confirmation: bool,
    /// Length of the speech after silence trimming, in seconds.
    pub speech_seconds: f32,
    /// Time spent trimming, transcribing and correcting, in milliseconds.
    pub timing_ms: f64,
}

/// A loaded whisper model ready to transcribe commands.
pub struct Transcriber {
    context: WhisperContext,
    header: GgmlHeader,
    options: TranscriberOptions,
}

impl std::fmt::Debug for Transcriber {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.debug_struct("Transcriber").field("header", &self.header).field("options", &self.options).finish()
    }
}

impl Transcriber {
    /// Loads the GGML whisper model at `model`, after checking that it is one.
    pub fn load(model: &Path, options: TranscriberOptions) -> Result<Self, SpeechError> {
        let header = inspect_ggml(model)?;
        whisper_rs::install_logging_hooks();
        let path_text = model.to_str().ok_or_else(|| SpeechError::WhisperLoad { path: model.to_path_buf() })?;
        let context = WhisperContext::new_with_params(path_text, WhisperContextParameters::default())
            .map_err(|_| SpeechError::WhisperLoad { path: model.to_path_buf() })?;
        Ok(Self { context, header, options })
    }

    /// The model's hyper-parameters.
    pub fn header(&self) -> &GgmlHeader {
        &self.header
    }

    /// Whether the model is multilingual (whisper.cpp's rule: n_vocab of 51865 or more). Such a
    /// model is still told to transcribe English, never to detect the language.
    pub fn is_multilingual(&self) -> bool {
        self.context.is_multilingual()
    }

    /// The options in use.
    pub fn options(&self) -> &TranscriberOptions {
        &self.options
    }

    /// Replaces the options.
    pub fn set_options(&mut self, options: TranscriberOptions) {
        self.options = options;
    }

    /// Transcribes a WAV file (see [`crate::load_wav`]) against the scene's object `labels`.
    pub fn transcribe_file(&mut self, wav: &Path, labels: &[String]) -> Result<Transcript, SpeechError> {
        let samples = crate::audio::load_wav(wav)?;
        self.transcribe(&samples, labels)
    }

    /// Transcribes 16 kHz mono `samples` holding one spoken command; `labels` are the object labels
    /// of the scene (empty when unknown).
    pub fn transcribe(&mut self, samples: &[f32], labels: &[String]) -> Result<Transcript, SpeechError> {
        let started = Instant::now();
        let filtered = self.options.front_end.process(samples);
        let speech = trim_silence(&filtered);
        if speech.is_empty() {
            return Err(SpeechError::NoSpeech);
        }
        let speech_seconds = speech.len() as f32 / WHISPER_SAMPLE_RATE as f32;
        if speech_seconds > MAX_SPEECH_SECONDS as f32 {
            return Err(SpeechError::TooLong { seconds: speech_seconds, max_seconds: MAX_SPEECH_SECONDS });
        }
        let mut padded;
        let speech = if speech.len() < MIN_SAMPLES {
            padded = speech.to_vec();
            padded.resize(MIN_SAMPLES, 0.0);
            &padded[..]
        } else {
            speech
        };
        let prompt_labels = if self.options.scene_prompt { labels } else { &[] };
        let prompt = initial_prompt(self.options.command_prompt, prompt_labels);
        let audio_ctx = self.options.window.audio_ctx(speech.len(), self.header.n_audio_ctx);
        let (heard, tokens) = self.run_whisper(speech, &prompt, audio_ctx)?;
        if heard.chars().all(|character| !character.is_alphanumeric()) {
            return Err(SpeechError::NoSpeech);
        }
        let (found, corrected) = self.corrections(&heard, labels);
        let replacements: Vec<_> =
            corrected.iter().map(|(span, correction)| (span.clone(), correction.corrected.as_str())).collect();
        let penalties: Vec<_> =
            corrected.iter().map(|(span, correction)| (span.clone(), correction.similarity)).collect();
        let words = word_confidences(&heard, &word_probabilities(&tokens, &heard), &penalties);
        // whisper starts some sentences in lower case; the command text always starts in upper case.
        let text = capitalise(&apply_replacements(&heard, &replacements));
        let reading = command_reading(&text, labels, &self.options.command_words);
        let reading_factor = if self.options.read_as_command { reading.factor() } else { 1.0 };
        let confidence = transcript_confidence(&words) * reading_factor;
        Ok(Transcript {
            text,
            heard,
            corrections: corrected.into_iter().map(|(_, correction)| correction).collect(),
            target: found.map(|found| found.label),
            confidence,
            words,
            unknown_words: reading.unknown_words,
            needs_confirmation: confidence < self.options.confirm_below,
            speech_seconds,
            timing_ms: started.elapsed().as_secs_f64() * 1000.0,
        })
    }

    /// The scene object `heard` names, and the corrections to make to it, each with its byte
    /// range in `heard`: the object phrase snapped to its label, and misheard command verbs that
    /// do not overlap it (with the options that turn them on).
    fn corrections(&self, heard: &str, labels: &[String]) -> (Option<ObjectMatch>, Vec<(Range<usize>, Correction)>) {
        let found = find_object(heard, labels, self.options.snap_to_scene);
        let mut corrected = Vec::new();
        if let Some(found) = &found
            && found.heard != found.corrected
        {
            let correction = Correction {
                heard: found.heard.clone(),
                corrected: found.corrected.clone(),
                label: found.label.clone(),
                similarity: found.score,
            };
            corrected.push((found.span.clone(), correction));
        }
        let verbs = if self.options.correct_verbs { find_misheard_verbs(heard) } else { Vec::new() };
        for verb in verbs {
            let overlaps_object = found.as_ref().is_some_and(|found| {
                found.heard != found.corrected && verb.span.start < found.span.end && found.span.start < verb.span.end
            });
            if overlaps_object {
                continue;
            }
            let correction = Correction {
                heard: verb.heard,
                corrected: verb.corrected,
                label: COMMAND_VERB_LABEL.to_string(),
                similarity: verb.score,
            };
            corrected.push((verb.span, correction));
        }
        (found, corrected)
    }

    /// One English whisper pass over `speech` with the configured decoding; returns the text with
    /// repetitions collapsed, and the decoded text tokens with their probabilities.
    fn run_whisper(
        &mut self,
        speech: &[f32],
        prompt: &str,
        audio_ctx: i32,
    ) -> Result<(String, Vec<DecodedToken>), SpeechError> {
        let strategy = match self.options.decoding {
            Decoding::Greedy => SamplingStrategy::Greedy { best_of: 1 },
            Decoding::BeamSearch { beam_size } => {
                SamplingStrategy::BeamSearch { beam_size: beam_size.clamp(1, 16) as i32, patience: -1.0 }
            }
        };
        let mut params = english_params(strategy, self.options.threads);
        if !self.options.temperature_fallback {
            params.set_temperature_inc(0.0);
        }
        params.set_audio_ctx(audio_ctx);
        let seconds = speech.len() as f32 / WHISPER_SAMPLE_RATE as f32;
        params.set_max_tokens((BASE_TOKENS + TOKENS_PER_SECOND * seconds).ceil() as i32);
        // Timestamp tokens stay on: with a shortened window they are what lets whisper see the
        // end of the speech; without them it repeats the command until the token limit.
        params.set_single_segment(true);
        params.set_suppress_nst(true);
        if !prompt.is_empty() {
            params.set_initial_prompt(prompt);
        }
        // A fresh state per command: whisper.cpp seeds the sampler of the temperature fallback
        // once per state, so a reused state makes a command's text depend on the ones before it.
        let mut state = new_state(&self.context)?;
        state.full(params, speech).map_err(|error| SpeechError::Whisper { detail: error.to_string() })?;
        let first_special = self.context.token_eot();
        let mut text = String::new();
        let mut tokens = Vec::new();
        for segment in state.as_iter() {
            let piece = segment.to_str_lossy().map_err(|error| SpeechError::Whisper { detail: error.to_string() })?;
            text.push_str(&piece);
            for index in 0..segment.n_tokens() {
                let Some(token) = segment.get_token(index) else { continue };
                // Ids from end-of-text on are special and timestamp tokens, not text.
                if token.token_id() >= first_special {
                    continue;
                }
                let token_text =
                    token.to_str_lossy().map_err(|error| SpeechError::Whisper { detail: error.to_string() })?;
                tokens.push(DecodedToken { text: token_text.into_owned(), probability: token.token_probability() });
            }
        }
        Ok((collapse_repetitions(&text), tokens))
    }

    /// The underlying whisper context, for comparisons against bare whisper-rs.
    pub(crate) fn context(&self) -> &WhisperContext {
        &self.context
    }
}

/// A decoding state for `context`.
pub(crate) fn new_state(context: &WhisperContext) -> Result<WhisperState, SpeechError> {
    context
        .create_state()
        .map_err(|error| SpeechError::Whisper { detail: format!("cannot create a decoding state: {error}") })
}

/// Greedy English decoding without timestamps or console output: whisper-rs as it comes.
pub(crate) fn bare_params<'a, 'b>(threads: usize) -> FullParams<'a, 'b> {
    english_params(SamplingStrategy::Greedy { best_of: 1 }, threads)
}

/// English decoding with `strategy` on `threads` threads, without past context or console output.
/// The language is set, not detected: a multilingual model gets the `<|en|>` and transcribe tokens
/// after start-of-transcript (an English-only model ignores the setting).
fn english_params<'a, 'b>(strategy: SamplingStrategy, threads: usize) -> FullParams<'a, 'b> {
    let mut params = FullParams::new(strategy);
    params.set_n_threads(threads.clamp(1, i32::MAX as usize) as i32);
    params.set_language(Some("en"));
    params.set_no_context(true);
    params.set_print_progress(false);
    params.set_print_realtime(false);
    params.set_print_special(false);
    params.set_print_timestamps(false);
    params
}

/// Whisper's text without the repetition it produces when the encoder window is shortened:
/// a sentence or clause identical to the one before it (or a cut-off start of it) is dropped,
/// and stray leading punctuation is trimmed. "Go left. Go left. Go le" becomes "Go left."
fn collapse_repetitions(text: &str) -> String {
    let normalise = |sentence: &str| -> String {
        sentence
            .chars()
            .filter(|c| c.is_alphanumeric() || c.is_whitespace())
            .collect::<String>()
            .to_lowercase()
            .split_whitespace()
            .collect::<Vec<_>>()
            .join(" ")
    };
    let mut kept: Vec<&str> = Vec::new();
    let mut last = String::new();
    for sentence in text.split_inclusive(['.', '!', '?', ',']) {
        let normal = normalise(sentence);
        if normal.is_empty() || (!last.is_empty() && last.starts_with(&normal)) {
            continue;
        }
        kept.push(sentence.trim());
        last = normal;
    }
    kept.join(" ").trim_start_matches(|c: char| !c.is_alphanumeric()).trim().to_string()
}

#[cfg(test)]
mod repetition_tests {
    use super::collapse_repetitions;

    #[test]
    fn repeated_sentences_and_cut_off_repeats_are_dropped() {
        assert_eq!(
            collapse_repetitions(" Go to the left. Go to the left. Go to the left. Go to the"),
            "Go to the left."
        );
        assert_eq!(
            collapse_repetitions("Stay far away from the glasses. Stay far away from the"),
            "Stay far away from the glasses."
        );
        assert_eq!(collapse_repetitions("Go higher, go higher, go higher."), "Go higher,");
    }

    #[test]
    fn different_sentences_and_leading_punctuation() {
        assert_eq!(collapse_repetitions(", past close to the mug."), "past close to the mug.");
        assert_eq!(collapse_repetitions("Go left. Then stop."), "Go left. Then stop.");
        assert_eq!(collapse_repetitions("Slowly, move left."), "Slowly, move left.");
        assert_eq!(collapse_repetitions("move closer"), "move closer");
    }
}
