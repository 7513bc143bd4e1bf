//! Measures the audio front end ([`speech::frontend`]) on the tuning set as it is and with
//! synthetic low-frequency noise mixed in at 10 dB SNR (brown noise; a 120 Hz sawtooth hum with a
//! 4 Hz wobble over brown noise): `cargo run -p speech --release --example front_end --
//! MODEL.ggml [RECORDINGS_DIR]`.
//!
//! The noisy copies are made here, in a temporary directory, from the tuning set's clips; the
//! held-out set's own noise is never used. These are the numbers the front end was chosen by.

use std::path::{Path, PathBuf};

use speech::evaluation::{RecordingSet, evaluate};
use speech::frontend::{Denoise, FrontEnd};
use speech::{Transcriber, TranscriberOptions, WHISPER_SAMPLE_RATE, load_wav, speech_bounds};

/// Signal-to-noise ratio of the mixed-in noise, dB.
const SNR_DB: f32 = 10.0;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let arguments: Vec<String> = std::env::args().skip(1).collect();
    let model = PathBuf::from(arguments.first().ok_or("usage: front_end MODEL.ggml [RECORDINGS_DIR]")?);
    let recordings = arguments
        .get(1)
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../recordings"));
    let only: Option<&str> = arguments.get(2).map(String::as_str);
    let tuning = RecordingSet::load(&recordings)?;
    print_processing_time(&tuning)?;
    let scratch = tempfile::tempdir()?;
    let mut sets = vec![("as recorded", tuning.clone())];
    for noise in [Noise::Brown, Noise::Hum] {
        sets.push((noise.name(), noisy_copy(&tuning, noise, &scratch.path().join(noise.name()))?));
    }
    let denoise = |over_subtraction, floor| Some(Denoise { over_subtraction, floor, noise_fraction: 0.1 });
    let front_ends = [
        ("none", FrontEnd::NONE),
        ("high-pass 100 Hz", FrontEnd { high_pass_hz: Some(100.0), denoise: None }),
        ("high-pass 200 Hz", FrontEnd { high_pass_hz: Some(200.0), denoise: None }),
        ("subtraction 1x, floor 0.3", FrontEnd { high_pass_hz: None, denoise: denoise(1.0, 0.3) }),
        ("subtraction 1x, floor 0.5", FrontEnd { high_pass_hz: None, denoise: denoise(1.0, 0.5) }),
        ("subtraction 2x, floor 0.3", FrontEnd { high_pass_hz: None, denoise: denoise(2.0, 0.3) }),
    ];
    let mut transcriber = Transcriber::load(&model, TranscriberOptions::default())?;
    for (name, front_end) in front_ends {
        if only.is_some_and(|only| !name.starts_with(only)) {
            continue;
        }
        for (set_name, set) in &sets {
            let options = TranscriberOptions { front_end, ..TranscriberOptions::default() };
            let evaluation = evaluate(&mut transcriber, set, options)?;
            println!(
                "{name:<46} {set_name:<12} WER {:5.1} %  targets {}/{}  wrong {:2} ({} confident)  asked {:2}  {:.0} ms/clip",
                100.0 * evaluation.word_error_rate,
                evaluation.targets_recovered,
                evaluation.targets_named,
                evaluation.wrong_commands,
                evaluation.confident_wrong_commands,
                evaluation.confirmations_asked,
                evaluation.mean_timing_ms,
            );
        }
    }
    Ok(())
}

/// Prints how long the subtraction ([`Denoise::MILD`]) takes over each clip of `set` (median and slowest).
fn print_processing_time(set: &RecordingSet) -> Result<(), Box<dyn std::error::Error>> {
    let mut milliseconds = Vec::with_capacity(set.clips.len());
    for clip in &set.clips {
        let samples = load_wav(&set.path(clip))?;
        let started = std::time::Instant::now();
        std::hint::black_box(FrontEnd { high_pass_hz: None, denoise: Some(Denoise::MILD) }.process(&samples));
        milliseconds.push(started.elapsed().as_secs_f64() * 1000.0);
    }
    milliseconds.sort_by(f64::total_cmp);
    let median = milliseconds.get(milliseconds.len() / 2).copied().unwrap_or(0.0);
    let slowest = milliseconds.last().copied().unwrap_or(0.0);
    println!("front end alone: median {median:.2} ms, slowest {slowest:.2} ms a clip");
    Ok(())
}

/// Synthetic noise mixed into the tuning set's clips.
#[derive(Debug, Clone, Copy)]
enum Noise {
    /// Brown (1/f²) noise.
    Brown,
    /// A 120 Hz sawtooth whose pitch wobbles by ±3 % at 4 Hz, over brown noise 10 dB below it.
    Hum,
}

impl Noise {
    fn name(self) -> &'static str {
        match self {
            Noise::Brown => "brown 10 dB",
            Noise::Hum => "hum 10 dB",
        }
    }

    /// `length` samples of the noise at 16 kHz, RMS 1.
    fn samples(self, length: usize, seed: u64) -> Vec<f32> {
        let brown = normalised(brown_noise(length, seed));
        let noise = match self {
            Noise::Brown => brown,
            Noise::Hum => {
                let rate = WHISPER_SAMPLE_RATE as f32;
                let mut phase = 0.0_f32;
                let hum: Vec<f32> = (0..length)
                    .map(|index| {
                        let time = index as f32 / rate;
                        let pitch = 120.0 * (1.0 + 0.03 * (2.0 * std::f32::consts::PI * 4.0 * time).sin());
                        phase = (phase + pitch / rate).fract();
                        2.0 * phase - 1.0
                    })
                    .collect();
                normalised(hum).iter().zip(&brown).map(|(hum, brown)| hum + 0.316 * brown).collect()
            }
        };
        normalised(noise)
    }
}

/// Integrated white noise from a xorshift generator, with a slow leak so it does not drift.
fn brown_noise(length: usize, seed: u64) -> Vec<f32> {
    let mut state = seed | 1;
    let mut level = 0.0_f32;
    (0..length)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            let white = (state >> 40) as f32 / (1u64 << 24) as f32 - 0.5;
            level = 0.998 * level + white;
            level
        })
        .collect()
}

fn rms(samples: &[f32]) -> f32 {
    (samples.iter().map(|sample| sample * sample).sum::<f32>() / samples.len().max(1) as f32).sqrt()
}

fn normalised(samples: Vec<f32>) -> Vec<f32> {
    let level = rms(&samples).max(f32::MIN_POSITIVE);
    samples.into_iter().map(|sample| sample / level).collect()
}

/// A copy of `set` in `directory` with `noise` mixed into every clip at [`SNR_DB`] against the
/// RMS of the clip's speech.
fn noisy_copy(set: &RecordingSet, noise: Noise, directory: &Path) -> Result<RecordingSet, Box<dyn std::error::Error>> {
    std::fs::create_dir_all(directory)?;
    let mut copy = set.clone();
    copy.directory = directory.to_path_buf();
    for (index, clip) in set.clips.iter().enumerate() {
        let samples = load_wav(&set.path(clip))?;
        let bounds = speech_bounds(&samples).ok_or("a tuning clip without speech")?;
        let noise_level = rms(&samples[bounds]) / 10f32.powf(SNR_DB / 20.0);
        let noise = noise.samples(samples.len(), 0x5eed + index as u64);
        let mixed: Vec<f32> =
            samples.iter().zip(&noise).map(|(sample, noise)| (sample + noise_level * noise).clamp(-1.0, 1.0)).collect();
        let file = directory.join(&copy.clips[index].file);
        let spec = hound::WavSpec {
            channels: 1,
            sample_rate: WHISPER_SAMPLE_RATE,
            bits_per_sample: 32,
            sample_format: hound::SampleFormat::Float,
        };
        let mut writer = hound::WavWriter::create(&file, spec)?;
        for sample in mixed {
            writer.write_sample(sample)?;
        }
        writer.finalize()?;
    }
    Ok(copy)
}
