//! WAV decoding, format conversion and silence trimming, without a model.

use std::path::Path;

use speech::{
    MAX_WAV_BYTES, MAX_WAV_SECONDS, SpeechError, WHISPER_SAMPLE_RATE, load_wav, to_whisper_format, trim_silence,
};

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

#[test]
fn a_rate_with_a_large_prime_factor_keeps_the_whole_length() {
    // 383,999 Hz makes the resampler hold back a whole second; the flush used to stop early.
    let tone = sine(440.0, 383_999, 0.1, 0.5);
    assert_eq!(to_whisper_format(&tone, 383_999, 1).unwrap().len(), 1_600);
}

#[test]
fn a_length_that_is_a_whole_number_of_chunks_resamples() {
    // 384,000 samples are exactly 375 resampler chunks; the empty last chunk used to be an error.
    let tone = sine(440.0, 384_000, 1.0, 0.5);
    assert_eq!(to_whisper_format(&tone, 384_000, 1).unwrap().len(), 16_000);
}

#[test]
fn a_device_is_refused_as_not_a_regular_file() {
    let error = load_wav(Path::new("/dev/zero")).unwrap_err();
    assert!(
        error.to_string().ends_with("is not a WAV file: it is not a regular file (a device, pipe or socket)"),
        "{error}"
    );
}

#[test]
fn a_header_announcing_more_than_the_longest_duration_is_refused_before_decoding() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("long.wav");
    write_wav(&path, spec(16_000, 1, 16, hound::SampleFormat::Int), &vec![vec![0.1]; 16]);
    let mut bytes = std::fs::read(&path).unwrap();
    let announced = (MAX_WAV_SECONDS + 1) * 16_000 * 2;
    bytes[40..44].copy_from_slice(&announced.to_le_bytes());
    std::fs::write(&path, bytes).unwrap();
    let error = load_wav(&path).unwrap_err();
    assert!(matches!(error, SpeechError::WavTooLong { .. }), "{error:?}");
    assert!(error.to_string().contains("lasts 61.0 s; WAV files over 60 s are refused"), "{error}");
}

#[test]
fn a_sample_rate_outside_the_range_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("slow.wav");
    write_wav(&path, spec(500, 1, 16, hound::SampleFormat::Int), &vec![vec![0.1]; 16]);
    let error = load_wav(&path).unwrap_err();
    assert!(error.to_string().contains("a sample rate of 500 Hz (rates from 1000 to 384000 Hz are read)"), "{error}");
}

#[test]
fn a_nan_float_sample_is_refused_and_loud_ones_are_clipped() {
    let dir = tempfile::tempdir().unwrap();
    let float = spec(16_000, 1, 32, hound::SampleFormat::Float);
    let nan = dir.path().join("nan.wav");
    write_wav(&nan, float, &[vec![0.1], vec![f32::NAN], vec![0.1]]);
    assert!(matches!(load_wav(&nan), Err(SpeechError::NonFiniteSample { index: 1, .. })));
    let loud = dir.path().join("loud.wav");
    write_wav(&loud, float, &[vec![0.5], vec![3e38], vec![-7.0]]);
    assert_eq!(load_wav(&loud).unwrap(), vec![0.5, 1.0, -1.0]);
}

#[test]
fn a_wav_file_over_the_size_limit_is_refused_before_it_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("huge.wav");
    std::fs::File::create(&path).unwrap().set_len(MAX_WAV_BYTES + 1).unwrap();
    let error = load_wav(&path).unwrap_err();
    assert!(matches!(error, SpeechError::WavTooLarge { bytes, .. } if bytes == MAX_WAV_BYTES + 1), "{error:?}");
}
