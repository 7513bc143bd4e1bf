//! WAV decoding, format conversion and silence trimming, without a model.

use std::path::Path;

use speech::{SpeechError, WHISPER_SAMPLE_RATE, load_wav, to_whisper_format, trim_silence};

fn write_wav(path: &Path, spec: hound::WavSpec, frames: &[Vec<f32>]) {
    let mut writer = hound::WavWriter::create(path, spec).unwrap();
    for frame in frames {
        for &value in frame {
            match (spec.sample_format, spec.bits_per_sample) {
                (hound::SampleFormat::Float, _) => writer.write_sample(value).unwrap(),
                (hound::SampleFormat::Int, 8) => writer.write_sample((value * 127.0) as i8).unwrap(),
                (hound::SampleFormat::Int, 16) => writer.write_sample((value * 32767.0) as i16).unwrap(),
                (hound::SampleFormat::Int, bits) => {
                    writer.write_sample((value * ((1i64 << (bits - 1)) - 1) as f32) as i32).unwrap()
                }
            }
        }
    }
    writer.finalize().unwrap();
}

fn sine(frequency: f32, rate: u32, seconds: f32, amplitude: f32) -> Vec<f32> {
    let count = (rate as f32 * seconds) as usize;
    (0..count).map(|i| amplitude * (2.0 * std::f32::consts::PI * frequency * i as f32 / rate as f32).sin()).collect()
}

/// Zero crossings per second of `samples` at 16 kHz, half of which is the dominant frequency.
fn dominant_frequency(samples: &[f32]) -> f32 {
    let crossings = samples.windows(2).filter(|pair| (pair[0] < 0.0) != (pair[1] < 0.0)).count();
    crossings as f32 / 2.0 / (samples.len() as f32 / WHISPER_SAMPLE_RATE as f32)
}

fn spec(rate: u32, channels: u16, bits: u16, format: hound::SampleFormat) -> hound::WavSpec {
    hound::WavSpec { channels, sample_rate: rate, bits_per_sample: bits, sample_format: format }
}

#[test]
fn wav_of_any_rate_depth_and_channels_becomes_16k_mono_with_pitch_and_length_kept() {
    let dir = tempfile::tempdir().unwrap();
    let cases = [
        (44_100, 2, 24, hound::SampleFormat::Int),
        (48_000, 1, 16, hound::SampleFormat::Int),
        (8_000, 1, 8, hound::SampleFormat::Int),
        (22_050, 2, 32, hound::SampleFormat::Float),
        (16_000, 1, 16, hound::SampleFormat::Int),
        (32_000, 6, 32, hound::SampleFormat::Int),
    ];
    for (rate, channels, bits, format) in cases {
        let tone = sine(440.0, rate, 1.0, 0.5);
        let frames: Vec<Vec<f32>> = tone.iter().map(|&value| vec![value; usize::from(channels)]).collect();
        let path = dir.path().join(format!("tone_{rate}_{channels}_{bits}.wav"));
        write_wav(&path, spec(rate, channels, bits, format), &frames);

        let samples = load_wav(&path).unwrap();
        assert!(
            samples.len().abs_diff(16_000) <= 1,
            "{rate} Hz {channels} ch {bits} bit: {} samples for 1 s",
            samples.len()
        );
        let frequency = dominant_frequency(&samples[1_000..15_000]);
        assert!((frequency - 440.0).abs() < 5.0, "{rate} Hz: tone came out at {frequency} Hz");
        let peak = samples[1_000..15_000].iter().fold(0f32, |peak, value| peak.max(value.abs()));
        assert!((peak - 0.5).abs() < 0.03, "{rate} Hz {bits} bit: peak {peak}, expected 0.5");
    }
}

#[test]
fn stereo_is_mixed_down_by_averaging_the_channels() {
    let interleaved = [1.0, 0.0, 0.5, -0.5, -1.0, -1.0];
    assert_eq!(to_whisper_format(&interleaved, 16_000, 2).unwrap(), vec![0.5, 0.0, -1.0]);
}

#[test]
fn zero_channels_or_zero_rate_is_an_error() {
    assert!(matches!(to_whisper_format(&[0.0], 16_000, 0), Err(SpeechError::BadAudioFormat { channels: 0, .. })));
    assert!(matches!(to_whisper_format(&[0.0], 0, 1), Err(SpeechError::BadAudioFormat { sample_rate: 0, .. })));
}

#[test]
fn missing_file_is_reported_as_not_found() {
    let error = load_wav(Path::new("/no/such/command.wav")).unwrap_err();
    assert!(matches!(error, SpeechError::AudioNotFound { .. }), "{error:?}");
    assert!(error.to_string().contains("/no/such/command.wav"));
}

#[test]
fn zero_length_file_is_reported_as_empty() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("empty.wav");
    std::fs::write(&path, b"").unwrap();
    assert!(matches!(load_wav(&path), Err(SpeechError::EmptyFile { .. })));
}

#[test]
fn text_file_is_reported_as_not_a_wav() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("notes.wav");
    std::fs::write(&path, "move closer to the bottle\n").unwrap();
    let error = load_wav(&path).unwrap_err();
    assert!(matches!(error, SpeechError::NotWav { .. }), "{error:?}");
    assert!(error.to_string().contains("notes.wav"));
}

#[test]
fn truncated_wav_is_reported_as_truncated() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("whole.wav");
    let tone = sine(300.0, 16_000, 1.0, 0.3);
    write_wav(&path, spec(16_000, 1, 16, hound::SampleFormat::Int), &tone.iter().map(|&v| vec![v]).collect::<Vec<_>>());
    let bytes = std::fs::read(&path).unwrap();
    for cut in [bytes.len() / 2, bytes.len() - 1, 30] {
        let truncated = dir.path().join(format!("cut_{cut}.wav"));
        std::fs::write(&truncated, &bytes[..cut]).unwrap();
        let error = load_wav(&truncated).unwrap_err();
        assert!(matches!(error, SpeechError::TruncatedWav { .. }), "cut at {cut}: {error:?}");
    }
}

#[test]
fn wav_with_a_header_and_no_samples_is_reported_as_empty() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("header_only.wav");
    write_wav(&path, spec(16_000, 1, 16, hound::SampleFormat::Int), &[]);
    assert!(matches!(load_wav(&path), Err(SpeechError::NoSamples { .. })));
}

#[test]
fn silence_around_speech_is_trimmed_to_a_short_margin() {
    let rate = WHISPER_SAMPLE_RATE;
    let mut samples = vec![0.0; rate as usize];
    samples.extend(sine(200.0, rate, 1.0, 0.3));
    samples.extend(vec![0.0; 2 * rate as usize]);
    let trimmed = trim_silence(&samples);
    let seconds = trimmed.len() as f32 / rate as f32;
    assert!((1.2..1.4).contains(&seconds), "kept {seconds} s of 4 s around 1 s of sound");
}

#[test]
fn noise_floor_is_trimmed_like_silence() {
    let rate = WHISPER_SAMPLE_RATE;
    // A quiet hum 30 dB under the "speech", before and after it.
    let hum = sine(50.0, rate, 1.0, 0.01);
    let mut samples = hum.clone();
    samples.extend(sine(300.0, rate, 1.0, 0.3).iter().zip(&hum).map(|(a, b)| a + b));
    samples.extend(&hum);
    let seconds = trim_silence(&samples).len() as f32 / rate as f32;
    assert!((1.2..1.4).contains(&seconds), "kept {seconds} s");
}

#[test]
fn pure_silence_trims_to_nothing() {
    assert!(trim_silence(&vec![0.0; 48_000]).is_empty());
    assert!(trim_silence(&[]).is_empty());
}
