//! Audio in: WAV files of any rate, depth and channel count become 16 kHz mono f32, and the
//! silence around the speech is cut off.

use std::fs::File;
use std::io::{BufReader, Read};
use std::path::Path;

use rubato::{FftFixedIn, Resampler};

use crate::SpeechError;

/// The sample rate whisper works at.
pub const WHISPER_SAMPLE_RATE: u32 = 16_000;

/// The largest WAV file read (bytes): 64 MiB, a minute of 96 kHz stereo 32-bit audio and more.
pub const MAX_WAV_BYTES: u64 = 64 << 20;
/// The longest WAV file decoded (seconds): a spoken command lasts a few seconds, and whisper
/// hears at most [`MAX_SPEECH_SECONDS`](crate::MAX_SPEECH_SECONDS) of speech after trimming.
pub const MAX_WAV_SECONDS: u32 = 60;
/// The sample rates (Hz) a WAV file may have: from telephone-grade well below 8 kHz to studio
/// 384 kHz. Others are refused (the resampler's work grows with the rate's prime factors).
pub const WAV_SAMPLE_RATES: std::ops::RangeInclusive<u32> = 1_000..=384_000;

/// Reads a WAV file and returns its audio as 16 kHz mono samples in [-1, 1] (float samples
/// beyond ±1, and the resampler's ringing beyond it, are clipped). Only a regular file of at most [`MAX_WAV_BYTES`], lasting at most
/// [`MAX_WAV_SECONDS`] at a rate in [`WAV_SAMPLE_RATES`], is decoded; the duration and rate are
/// checked from the header, before any sample is read.
pub fn load_wav(path: &Path) -> Result<Vec<f32>, SpeechError> {
    let file = open_wav(path)?;
    let reader =
        hound::WavReader::new(BufReader::new(file.take(MAX_WAV_BYTES))).map_err(|error| wav_error(path, error))?;
    let spec = reader.spec();
    check_header(path, &spec, reader.duration())?;
    let expected = reader.len() as usize;
    let samples = decode(path, reader)?;
    if samples.len() < expected {
        return Err(SpeechError::TruncatedWav {
            path: path.to_path_buf(),
            reason: format!("the header announces {expected} samples, the file holds {}", samples.len()),
        });
    }
    if samples.is_empty() {
        return Err(SpeechError::NoSamples { path: path.to_path_buf() });
    }
    let mut audio = to_whisper_format(&samples, spec.sample_rate, spec.channels)?;
    audio.iter_mut().for_each(|sample| *sample = sample.clamp(-1.0, 1.0));
    Ok(audio)
}

/// Opens `path` if it is a non-empty regular file of at most [`MAX_WAV_BYTES`]; its kind is
/// checked before it is opened (opening a pipe would block).
fn open_wav(path: &Path) -> Result<File, SpeechError> {
    let metadata = match std::fs::metadata(path) {
        Ok(metadata) => metadata,
        Err(error) if error.kind() == std::io::ErrorKind::NotFound => {
            return Err(SpeechError::AudioNotFound { path: path.to_path_buf() });
        }
        Err(source) => return Err(SpeechError::io(path, source)),
    };
    let not_wav = |reason: &str| SpeechError::NotWav { path: path.to_path_buf(), reason: reason.into() };
    if metadata.is_dir() {
        return Err(not_wav("it is a directory"));
    }
    if !metadata.is_file() {
        return Err(not_wav("it is not a regular file (a device, pipe or socket)"));
    }
    if metadata.len() == 0 {
        return Err(SpeechError::EmptyFile { path: path.to_path_buf() });
    }
    if metadata.len() > MAX_WAV_BYTES {
        return Err(SpeechError::WavTooLarge { path: path.to_path_buf(), bytes: metadata.len(), max: MAX_WAV_BYTES });
    }
    File::open(path).map_err(|source| SpeechError::io(path, source))
}

/// Refuses a sample rate outside [`WAV_SAMPLE_RATES`] or a duration over [`MAX_WAV_SECONDS`].
fn check_header(path: &Path, spec: &hound::WavSpec, frames: u32) -> Result<(), SpeechError> {
    if !WAV_SAMPLE_RATES.contains(&spec.sample_rate) {
        return Err(SpeechError::UnsupportedWav {
            path: path.to_path_buf(),
            detail: format!(
                "a sample rate of {} Hz (rates from {} to {} Hz are read)",
                spec.sample_rate,
                WAV_SAMPLE_RATES.start(),
                WAV_SAMPLE_RATES.end()
            ),
        });
    }
    let seconds = f64::from(frames) / f64::from(spec.sample_rate);
    if seconds > f64::from(MAX_WAV_SECONDS) {
        return Err(SpeechError::WavTooLong { path: path.to_path_buf(), seconds, max_seconds: MAX_WAV_SECONDS });
    }
    Ok(())
}

/// Every sample of `reader` as f32 in [-1, 1]; non-finite float samples are refused.
fn decode<R: std::io::Read>(path: &Path, reader: hound::WavReader<R>) -> Result<Vec<f32>, SpeechError> {
    let spec = reader.spec();
    let expected = reader.len();
    let samples: Vec<f32> = match spec.sample_format {
        hound::SampleFormat::Float => {
            if spec.bits_per_sample != 32 {
                return Err(SpeechError::UnsupportedWav {
                    path: path.to_path_buf(),
                    detail: format!("{}-bit float samples (only 32-bit float is read)", spec.bits_per_sample),
                });
            }
            reader.into_samples::<f32>().collect::<Result<_, _>>()
        }
        hound::SampleFormat::Int => {
            let scale = 1.0 / (1u64 << spec.bits_per_sample.clamp(1, 32).saturating_sub(1)) as f32;
            reader
                .into_samples::<i32>()
                .map(|sample| sample.map(|value| value as f32 * scale))
                .collect::<Result<_, _>>()
        }
    }
    .map_err(|error| match error {
        hound::Error::IoError(io) => SpeechError::TruncatedWav {
            path: path.to_path_buf(),
            reason: format!("the header announces {expected} samples but the data ends early ({io})"),
        },
        other => wav_error(path, other),
    })?;
    if let Some(index) = samples.iter().position(|sample| !sample.is_finite()) {
        return Err(SpeechError::NonFiniteSample { path: path.to_path_buf(), index });
    }
    Ok(samples.into_iter().map(|sample| sample.clamp(-1.0, 1.0)).collect())
}

fn wav_error(path: &Path, error: hound::Error) -> SpeechError {
    let path = path.to_path_buf();
    match error {
        // hound reports a short read as `Other` ("Failed to read enough bytes") or `UnexpectedEof`.
        hound::Error::IoError(io)
            if matches!(io.kind(), std::io::ErrorKind::UnexpectedEof | std::io::ErrorKind::Other) =>
        {
            SpeechError::TruncatedWav { path, reason: "the file ends inside the WAV header".into() }
        }
        hound::Error::IoError(source) => SpeechError::Io { path, source },
        hound::Error::FormatError(reason) => SpeechError::NotWav { path, reason: reason.into() },
        hound::Error::TooWide => SpeechError::UnsupportedWav { path, detail: "samples wider than 32 bits".into() },
        hound::Error::UnfinishedSample => {
            SpeechError::TruncatedWav { path, reason: "the data ends in the middle of a sample".into() }
        }
        hound::Error::Unsupported => {
            SpeechError::UnsupportedWav { path, detail: "an encoding other than PCM or IEEE float".into() }
        }
        hound::Error::InvalidSampleFormat => {
            SpeechError::UnsupportedWav { path, detail: "an invalid bit depth for its sample format".into() }
        }
    }
}

/// Mixes interleaved `channels`-channel audio at `sample_rate` Hz down to mono and resamples it to
/// 16 kHz.
pub fn to_whisper_format(interleaved: &[f32], sample_rate: u32, channels: u16) -> Result<Vec<f32>, SpeechError> {
    let bad = |detail: &str| SpeechError::BadAudioFormat { sample_rate, channels, detail: detail.into() };
    if channels == 0 {
        return Err(bad("a stream needs at least one channel"));
    }
    if sample_rate == 0 {
        return Err(bad("the sample rate must be positive"));
    }
    let mono: Vec<f32> = if channels == 1 {
        interleaved.to_vec()
    } else {
        let scale = 1.0 / f32::from(channels);
        interleaved.chunks_exact(usize::from(channels)).map(|frame| frame.iter().sum::<f32>() * scale).collect()
    };
    resample(&mono, sample_rate, WHISPER_SAMPLE_RATE).map_err(|detail| bad(&detail))
}

/// Resamples mono audio from `from_hz` to `to_hz` with an FFT resampler, compensating its delay so
/// the output lines up with the input and has `len · to / from` samples.
///
/// The input goes in 1024-sample chunks (the last one zero-padded), then zeros until the delayed
/// output is complete: the resampler holds back up to one FFT block, which for a rate with a large
/// prime factor is many chunks long, so an empty result from one chunk does not mean the end.
fn resample(mono: &[f32], from_hz: u32, to_hz: u32) -> Result<Vec<f32>, String> {
    if from_hz == to_hz || mono.is_empty() {
        return Ok(mono.to_vec());
    }
    const CHUNK: usize = 1024;
    let mut resampler =
        FftFixedIn::<f32>::new(from_hz as usize, to_hz as usize, CHUNK, 2, 1).map_err(|error| error.to_string())?;
    let expected = (mono.len() as u64 * u64::from(to_hz)).div_ceil(u64::from(from_hz)) as usize;
    let delay = resampler.output_delay();
    let wanted = expected + delay;
    let mut output = Vec::with_capacity(wanted + resampler.output_frames_max());
    let mut chunks = mono.chunks(CHUNK);
    while output.len() < wanted {
        let frames = match chunks.next() {
            Some(chunk) if chunk.len() == CHUNK => resampler.process(&[chunk], None),
            Some(rest) => resampler.process_partial(Some(&[rest]), None),
            None => resampler.process_partial::<&[f32]>(None, None),
        }
        .map_err(|error| error.to_string())?;
        output.extend_from_slice(&frames[0]);
    }
    Ok(output[delay..wanted].to_vec())
}

/// Length of one analysis frame for silence detection: 20 ms at 16 kHz.
const FRAME: usize = 320;
/// Kept before and after the speech so whisper hears its onset and decay: 150 ms.
const MARGIN: usize = 2_400;
/// Frames quieter than this RMS (about -60 dBFS) are silence whatever the recording.
const ABSOLUTE_FLOOR: f32 = 1e-3;

/// The part of 16 kHz mono `samples` that holds sound: leading and trailing silence removed, with a
/// 150 ms margin kept on each side. Empty when everything is silent.
///
/// A frame counts as sound when its RMS exceeds the larger of -60 dBFS, twice the quietest
/// frames' level (the noise floor) and the loudest frame's level less 40 dB.
pub fn trim_silence(samples: &[f32]) -> &[f32] {
    match speech_bounds(samples) {
        Some(bounds) => {
            let start = bounds.start.saturating_sub(MARGIN);
            let end = (bounds.end + MARGIN).min(samples.len());
            &samples[start..end]
        }
        None => &samples[..0],
    }
}

/// The sample range of 16 kHz mono `samples` from the first to the last frame that holds sound
/// (as [`trim_silence`] decides, without its margin); `None` when everything is silent.
pub fn speech_bounds(samples: &[f32]) -> Option<std::ops::Range<usize>> {
    let levels: Vec<f32> = samples
        .chunks(FRAME)
        .map(|frame| (frame.iter().map(|sample| sample * sample).sum::<f32>() / frame.len() as f32).sqrt())
        .collect();
    let loudest = levels.iter().copied().reduce(f32::max)?;
    let mut sorted = levels.clone();
    sorted.sort_by(f32::total_cmp);
    let noise_floor = sorted[sorted.len() / 10];
    let threshold = ABSOLUTE_FLOOR.max(noise_floor * 2.0).max(loudest * 0.01);
    let first = levels.iter().position(|&level| level > threshold);
    let last = levels.iter().rposition(|&level| level > threshold);
    Some(first? * FRAME..((last? + 1) * FRAME).min(samples.len()))
}
