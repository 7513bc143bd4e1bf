//! The audio front end on synthetic signals: the high-pass filter's response, and spectral
//! subtraction turning steady noise down while tones standing in for speech keep their level.

use speech::WHISPER_SAMPLE_RATE;
use speech::frontend::{Denoise, FrontEnd, high_pass};

const RATE: f32 = WHISPER_SAMPLE_RATE as f32;

fn sine(hz: f32, seconds: f32, amplitude: f32) -> Vec<f32> {
    let count = (seconds * RATE) as usize;
    (0..count).map(|index| amplitude * (2.0 * std::f32::consts::PI * hz * index as f32 / RATE).sin()).collect()
}

fn rms(samples: &[f32]) -> f32 {
    (samples.iter().map(|sample| sample * sample).sum::<f32>() / samples.len().max(1) as f32).sqrt()
}

fn db(ratio: f32) -> f32 {
    20.0 * ratio.log10()
}

/// Deterministic white noise in [-amplitude, amplitude].
fn white_noise(count: usize, amplitude: f32, seed: u64) -> Vec<f32> {
    let mut state = seed | 1;
    (0..count)
        .map(|_| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            amplitude * (2.0 * ((state >> 40) as f32 / (1u64 << 24) as f32) - 1.0)
        })
        .collect()
}

/// The level of `samples` after the filter, in dB against before, once the filter has settled.
fn gain_db(hz: f32, cutoff: f32) -> f32 {
    let input = sine(hz, 1.0, 0.5);
    let mut output = input.clone();
    high_pass(&mut output, cutoff);
    let settled = input.len() / 2..;
    db(rms(&output[settled.clone()]) / rms(&input[settled]))
}

#[test]
fn the_high_pass_filter_is_a_fourth_order_butterworth() {
    assert!((gain_db(100.0, 100.0) + 3.0).abs() < 0.3, "{} dB at the cut-off", gain_db(100.0, 100.0));
    // 10·log10(1 + 2^8) = 24.1 dB an octave below the cut-off.
    assert!((gain_db(50.0, 100.0) + 24.1).abs() < 0.5, "{} dB an octave below", gain_db(50.0, 100.0));
    for hz in [400.0, 1000.0, 4000.0] {
        assert!(gain_db(hz, 100.0).abs() < 0.1, "{} dB at {hz} Hz", gain_db(hz, 100.0));
    }
}

#[test]
fn a_cut_off_outside_the_band_leaves_the_samples_alone() {
    let input = sine(50.0, 0.2, 0.5);
    for cutoff in [0.0, -5.0, 8_000.0, f32::NAN] {
        let mut output = input.clone();
        high_pass(&mut output, cutoff);
        assert_eq!(output, input, "cut-off {cutoff}");
    }
}

/// Half a second of noise, a second of two tones over the noise, half a second of noise.
fn tones_in_noise(noise: f32) -> (Vec<f32>, std::ops::Range<usize>) {
    let pause = vec![0.0; (0.5 * RATE) as usize];
    let tones: Vec<f32> =
        sine(500.0, 1.0, 0.2).iter().zip(sine(1500.0, 1.0, 0.1)).map(|(low, high)| low + high).collect();
    let speech = pause.len()..pause.len() + tones.len();
    let clean: Vec<f32> = pause.iter().chain(&tones).chain(&pause).copied().collect();
    let noisy = clean.iter().zip(white_noise(clean.len(), noise, 7)).map(|(sample, noise)| sample + noise).collect();
    (noisy, speech)
}

const DENOISE: Denoise = Denoise::MILD;

#[test]
fn subtraction_turns_steady_noise_down_and_keeps_the_tones() {
    let (noisy, speech) = tones_in_noise(0.05);
    let denoised = DENOISE.apply(&noisy);
    assert_eq!(denoised.len(), noisy.len());
    let pause = 0..speech.start;
    let noise_drop = db(rms(&denoised[pause.clone()]) / rms(&noisy[pause]));
    // The floor keeps at least 0.3 of each bin (-10.5 dB); noise bins that happen to rise above
    // the mean keep more.
    assert!(noise_drop < -5.0, "the pause's noise changed by {noise_drop} dB");
    let tone_change = db(rms(&denoised[speech.clone()]) / rms(&noisy[speech]));
    assert!(tone_change.abs() < 1.0, "the tones changed by {tone_change} dB");
}

#[test]
fn subtraction_gives_a_clean_signal_back_and_leaves_a_short_clip_alone() {
    let (clean, _) = tones_in_noise(0.0);
    let denoised = DENOISE.apply(&clean);
    let error = clean.iter().zip(&denoised).map(|(a, b)| (a - b).abs()).fold(0.0, f32::max);
    assert!(error < 1e-4, "largest change {error}");
    let short = sine(300.0, 0.1, 0.3);
    assert_eq!(DENOISE.apply(&short), short);
    assert_eq!(FrontEnd::NONE.process(&short).as_ref(), &short[..]);
}
