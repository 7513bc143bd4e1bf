//! Latency of [`Transcriber`] against bare whisper-rs (full 30 s window, no prompt, untrimmed
//! audio) on the same clips in the same run. `sayshape bench` calls [`compare_with_bare_whisper`].

use std::time::Instant;

use serde::Serialize;

use crate::endpoint::{EndpointSettings, Endpointer, FRAME_SAMPLES, ListenState};
use crate::evaluation::RecordingSet;
use crate::transcriber::{Transcriber, bare_params, new_state};
use crate::{SpeechError, WHISPER_SAMPLE_RATE};

/// Timings of one clip, best of the repeats.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClipTiming {
    /// The clip's file.
    pub file: std::path::PathBuf,
    /// Length of the recording in seconds.
    pub audio_seconds: f64,
    /// [`Transcriber::transcribe`] latency in milliseconds.
    pub transcriber_ms: f64,
    /// Bare whisper-rs latency in milliseconds.
    pub bare_ms: f64,
}

/// Latency statistics over the clips.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct LatencySummary {
    /// Mean latency, milliseconds.
    pub mean_ms: f64,
    /// Median latency, milliseconds.
    pub p50_ms: f64,
    /// 90th percentile latency, milliseconds.
    pub p90_ms: f64,
    /// Slowest clip, milliseconds.
    pub max_ms: f64,
    /// Total latency over total audio length (below 1 is faster than real time).
    pub real_time_factor: f64,
}

/// The comparison of both ways of transcribing.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BenchmarkReport {
    /// Whisper threads used by both.
    pub threads: usize,
    /// Runs per clip and method (the fastest counts).
    pub repeats: usize,
    /// Per-clip timings.
    pub clips: Vec<ClipTiming>,
    /// Summary for the transcriber with its current options.
    pub transcriber: LatencySummary,
    /// Summary for bare whisper-rs.
    pub bare_whisper: LatencySummary,
    /// Clips of [`THREE_SECONDS`] (the goal is ≤ 0.4 s for a 3 s command).
    pub three_second_clips: usize,
    /// Summary for the transcriber on those clips.
    pub transcriber_three_seconds: LatencySummary,
    /// Summary for bare whisper-rs on those clips.
    pub bare_whisper_three_seconds: LatencySummary,
}

/// Recording lengths, in seconds, that count as a 3 s command.
pub const THREE_SECONDS: std::ops::RangeInclusive<f64> = 2.5..=3.5;

fn summarise(latencies_ms: &[f64], audio_seconds: f64) -> LatencySummary {
    let mut sorted = latencies_ms.to_vec();
    sorted.sort_by(f64::total_cmp);
    let quantile = |fraction: f64| {
        if sorted.is_empty() { 0.0 } else { sorted[((sorted.len() - 1) as f64 * fraction).round() as usize] }
    };
    let total: f64 = sorted.iter().sum();
    LatencySummary {
        mean_ms: total / sorted.len().max(1) as f64,
        p50_ms: quantile(0.5),
        p90_ms: quantile(0.9),
        max_ms: quantile(1.0),
        real_time_factor: total / 1000.0 / audio_seconds.max(f64::EPSILON),
    }
}

/// Times `transcriber` (with its current options, each clip against its scene's labels) and bare
/// whisper-rs on every clip of `set`, alternating, `repeats` times each (at least once); the fastest
/// run of each counts.
pub fn compare_with_bare_whisper(
    transcriber: &mut Transcriber,
    set: &RecordingSet,
    repeats: usize,
) -> Result<BenchmarkReport, SpeechError> {
    let repeats = repeats.max(1);
    let threads = transcriber.options().threads;
    let mut bare_state = new_state(transcriber.context())?;
    let mut clips = Vec::with_capacity(set.clips.len());
    for clip in &set.clips {
        let samples = crate::audio::load_wav(&set.path(clip))?;
        let labels = set.labels(&clip.scene);
        let mut transcriber_ms = f64::INFINITY;
        let mut bare_ms = f64::INFINITY;
        for _ in 0..repeats {
            let started = Instant::now();
            match transcriber.transcribe(&samples, labels) {
                Ok(_) | Err(SpeechError::NoSpeech) => {}
                Err(other) => return Err(other),
            }
            transcriber_ms = transcriber_ms.min(started.elapsed().as_secs_f64() * 1000.0);

            let started = Instant::now();
            bare_state
                .full(bare_params(threads), &samples)
                .map_err(|error| SpeechError::Whisper { detail: error.to_string() })?;
            bare_ms = bare_ms.min(started.elapsed().as_secs_f64() * 1000.0);
        }
        clips.push(ClipTiming {
            file: clip.file.clone(),
            audio_seconds: samples.len() as f64 / f64::from(WHISPER_SAMPLE_RATE),
            transcriber_ms,
            bare_ms,
        });
    }
    let three_seconds: Vec<ClipTiming> =
        clips.iter().filter(|clip| THREE_SECONDS.contains(&clip.audio_seconds)).cloned().collect();
    let (transcriber, bare_whisper) = summarise_both(&clips);
    let (transcriber_three_seconds, bare_whisper_three_seconds) = summarise_both(&three_seconds);
    Ok(BenchmarkReport {
        threads,
        repeats,
        transcriber,
        bare_whisper,
        three_second_clips: three_seconds.len(),
        transcriber_three_seconds,
        bare_whisper_three_seconds,
        clips,
    })
}

/// Summaries of the transcriber's and bare whisper-rs's timings of `clips`.
fn summarise_both(clips: &[ClipTiming]) -> (LatencySummary, LatencySummary) {
    let audio: f64 = clips.iter().map(|clip| clip.audio_seconds).sum();
    let ours: Vec<f64> = clips.iter().map(|clip| clip.transcriber_ms).collect();
    let bare: Vec<f64> = clips.iter().map(|clip| clip.bare_ms).collect();
    (summarise(&ours, audio), summarise(&bare, audio))
}

/// How one clip, streamed in 20 ms pieces as a microphone delivers it, was endpointed.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ClipEndpoint {
    /// The clip's file.
    pub file: std::path::PathBuf,
    /// Where the speech ends in the recording (seconds, [`crate::speech_bounds`]).
    pub speech_end_seconds: f64,
    /// Where the endpointer ended the utterance (seconds); `None` if it never started or ended
    /// before the recording's end.
    pub ended_at_seconds: Option<f64>,
    /// `ended_at_seconds` less `speech_end_seconds`: what endpointing adds after the speech.
    pub added_seconds: Option<f64>,
    /// Whether the captured utterance holds all of the speech.
    pub holds_all_speech: bool,
}

/// Endpointing over a recordings set.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EndpointReport {
    /// The endpointer's settings.
    pub settings: EndpointSettings,
    /// Clips whose utterance ended within the recording and holds all of the speech.
    pub clips_endpointed: usize,
    /// Clips in the set.
    pub clips: usize,
    /// Median time endpointing adds after the end of speech, seconds.
    pub added_p50_seconds: f64,
    /// Longest time endpointing adds after the end of speech, seconds (the goal is ≤ 0.5 s).
    pub added_max_seconds: f64,
    /// Per clip.
    pub per_clip: Vec<ClipEndpoint>,
}

/// Streams every clip of `set` through an [`Endpointer`] with `settings` in 20 ms pieces, and
/// measures when the utterance ends against where the speech ends.
pub fn endpointing(set: &RecordingSet, settings: EndpointSettings) -> Result<EndpointReport, SpeechError> {
    let rate = f64::from(WHISPER_SAMPLE_RATE);
    let mut per_clip = Vec::with_capacity(set.clips.len());
    for clip in &set.clips {
        let samples = crate::audio::load_wav(&set.path(clip))?;
        let speech = crate::audio::speech_bounds(&samples).unwrap_or(0..0);
        let mut endpointer = Endpointer::new(settings);
        let mut ended_at = None;
        for piece in samples.chunks(FRAME_SAMPLES) {
            if endpointer.push(piece) == ListenState::Ended {
                ended_at = Some(f64::from(endpointer.seconds_heard()));
                break;
            }
        }
        let captured = endpointer.utterance().len() as f64 / rate;
        let speech_end_seconds = speech.end as f64 / rate;
        let holds_all_speech = ended_at.is_some_and(|end| end - captured <= speech.start as f64 / rate);
        per_clip.push(ClipEndpoint {
            file: clip.file.clone(),
            speech_end_seconds,
            ended_at_seconds: ended_at,
            added_seconds: ended_at.map(|end| end - speech_end_seconds),
            holds_all_speech,
        });
    }
    let mut added: Vec<f64> = per_clip.iter().filter_map(|clip| clip.added_seconds).collect();
    added.sort_by(f64::total_cmp);
    Ok(EndpointReport {
        settings,
        clips_endpointed: per_clip.iter().filter(|clip| clip.holds_all_speech).count(),
        clips: per_clip.len(),
        added_p50_seconds: added.get(added.len() / 2).copied().unwrap_or(0.0),
        added_max_seconds: added.last().copied().unwrap_or(0.0),
        per_clip,
    })
}
