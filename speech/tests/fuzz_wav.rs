//! Fuzz harness of the WAV loader (`load_wav`): mutations of the committed recordings and WAV
//! files with random headers (format, channels, rate, depth, announced sizes) and short data.
//! `cargo xtask fuzz` runs it longer.

use std::path::Path;
use std::time::Duration;

use fuzz_support::{Fuzz, Rng, files_in, read_corpus};
use speech::{MAX_WAV_SECONDS, WHISPER_SAMPLE_RATE, load_wav};

fn corpus() -> Vec<Vec<u8>> {
    read_corpus(files_in(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../recordings"), ".wav"))
}

/// A RIFF/WAVE file with a `fmt ` chunk of the given fields and a `data` chunk announcing
/// `announced` bytes and holding `data`.
fn wav_bytes(format: u16, channels: u16, rate: u32, bits: u16, announced: u32, data: &[u8]) -> Vec<u8> {
    let block_align = channels.wrapping_mul(bits.div_ceil(8));
    let mut bytes = b"RIFF".to_vec();
    bytes.extend(36u32.wrapping_add(announced).to_le_bytes());
    bytes.extend(b"WAVEfmt ");
    bytes.extend(16u32.to_le_bytes());
    bytes.extend(format.to_le_bytes());
    bytes.extend(channels.to_le_bytes());
    bytes.extend(rate.to_le_bytes());
    bytes.extend(rate.wrapping_mul(u32::from(block_align)).to_le_bytes());
    bytes.extend(block_align.to_le_bytes());
    bytes.extend(bits.to_le_bytes());
    bytes.extend(b"data");
    bytes.extend(announced.to_le_bytes());
    bytes.extend(data);
    bytes
}

/// A WAV file with random, often odd, header fields and up to 8 KiB of data.
fn generated_wav(rng: &mut Rng) -> Vec<u8> {
    let format = *rng.pick(&[1, 3, 2, 0xfffe, 0]);
    let channels = *rng.pick(&[1, 1, 2, 3, 6, 8, 255, 0, u16::MAX]);
    let rate =
        *rng.pick(&[16_000, 8_000, 44_100, 48_000, 22_050, 999, 1_000, 383_999, 384_000, 384_001, 1, 0, u32::MAX]);
    let bits = *rng.pick(&[16, 8, 24, 32, 64, 0, 1, 12, 33]);
    let len = rng.below(8 << 10);
    let data = rng.bytes(len);
    let announced = match rng.below(4) {
        0 => u32::MAX,
        1 => rng.next_u64() as u32,
        _ => data.len() as u32,
    };
    wav_bytes(format, channels, rate, bits, announced, &data)
}

/// Loads `input` from a file; accepted audio is finite, within [-1, 1] and at most
/// [`MAX_WAV_SECONDS`] long at 16 kHz.
fn check(input: &[u8], path: &Path) -> bool {
    std::fs::write(path, input).unwrap();
    let Ok(samples) = load_wav(path) else { return false };
    assert!(!samples.is_empty());
    assert!(samples.iter().all(|sample| sample.is_finite() && sample.abs() <= 1.0), "a sample out of range");
    let most = (MAX_WAV_SECONDS * WHISPER_SAMPLE_RATE) as usize + WHISPER_SAMPLE_RATE as usize;
    assert!(samples.len() <= most, "{} samples from {} bytes", samples.len(), input.len());
    true
}

#[test]
fn fuzz_wav_loader_never_panics_and_accepts_only_bounded_audio() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("input.wav");
    let report = Fuzz::new("wav", corpus())
        .generator(generated_wav)
        .max_len(256 << 10)
        .case_limit(Duration::from_secs(1))
        .cases(3_000)
        .run(|input| check(input, &path));
    assert!(report.accepted > 0, "no case was accepted: {report}");
}
