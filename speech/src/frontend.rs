//! An audio front end before whisper, measured for #17 and off by default
//! ([`TranscriberOptions::front_end`](crate::TranscriberOptions::front_end)): a high-pass filter
//! (speech carries nothing whisper needs below about 100 Hz, where fan and motor hum and brown
//! rumble put most of their energy) and a spectral subtraction of the steady noise, estimated from
//! the clip's quietest windows (the pauses around the command). `examples/front_end.rs` measures
//! both on the tuning set and on copies of it in synthetic brown noise and hum.

use std::borrow::Cow;
use std::sync::Arc;

use rustfft::num_complex::Complex32;
use rustfft::{Fft, FftPlanner};
use serde::Serialize;

use crate::audio::WHISPER_SAMPLE_RATE;

/// What the front end does to 16 kHz mono samples before whisper hears them.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct FrontEnd {
    /// Cut-off (Hz) of a 4th-order Butterworth high-pass filter; `None` leaves the low end alone.
    pub high_pass_hz: Option<f32>,
    /// Spectral subtraction of the steady noise; `None` leaves the noise in.
    pub denoise: Option<Denoise>,
}

impl FrontEnd {
    /// No processing: whisper hears the samples as they are.
    pub const NONE: FrontEnd = FrontEnd { high_pass_hz: None, denoise: None };

    /// `samples` (16 kHz mono) after the front end; borrowed as they are when it does nothing.
    pub fn process<'a>(&self, samples: &'a [f32]) -> Cow<'a, [f32]> {
        if *self == FrontEnd::NONE {
            return Cow::Borrowed(samples);
        }
        let mut audio = samples.to_vec();
        if let Some(cutoff) = self.high_pass_hz {
            high_pass(&mut audio, cutoff);
        }
        match self.denoise {
            Some(denoise) => Cow::Owned(denoise.apply(&audio)),
            None => Cow::Owned(audio),
        }
    }
}

/// A 4th-order Butterworth high-pass filter at `cutoff_hz` over 16 kHz `samples`, in place: two
/// cascaded biquads (the RBJ cookbook's high-pass with the Butterworth pole pairs' Q values),
/// -3 dB at the cut-off and 24 dB per octave below it.
pub fn high_pass(samples: &mut [f32], cutoff_hz: f32) {
    let nyquist = WHISPER_SAMPLE_RATE as f32 / 2.0;
    if !(cutoff_hz > 0.0 && cutoff_hz < nyquist) {
        return;
    }
    // Q of the two pole pairs of a 4th-order Butterworth filter: 1 / (2 cos(π/8)), 1 / (2 cos(3π/8)).
    for q in [0.541_196_1_f32, 1.306_563] {
        Biquad::high_pass(cutoff_hz, q).filter(samples);
    }
}

/// One second-order section in direct form I, coefficients normalised by a0.
#[derive(Debug, Clone, Copy)]
struct Biquad {
    b: [f32; 3],
    a: [f32; 2],
}

impl Biquad {
    fn high_pass(cutoff_hz: f32, q: f32) -> Self {
        let omega = 2.0 * std::f32::consts::PI * cutoff_hz / WHISPER_SAMPLE_RATE as f32;
        let alpha = omega.sin() / (2.0 * q);
        let cos = omega.cos();
        let a0 = 1.0 + alpha;
        let b0 = (1.0 + cos) / 2.0 / a0;
        Self { b: [b0, -2.0 * b0, b0], a: [-2.0 * cos / a0, (1.0 - alpha) / a0] }
    }

    fn filter(&self, samples: &mut [f32]) {
        let (mut x1, mut x2, mut y1, mut y2) = (0.0_f32, 0.0_f32, 0.0_f32, 0.0_f32);
        for sample in samples.iter_mut() {
            let x0 = *sample;
            let y0 = self.b[0] * x0 + self.b[1] * x1 + self.b[2] * x2 - self.a[0] * y1 - self.a[1] * y2;
            (x2, x1, y2, y1) = (x1, x0, y1, y0);
            *sample = y0;
        }
    }
}

/// Samples per analysis window of the spectral subtraction: 32 ms at 16 kHz.
const WINDOW: usize = 512;
/// Hop between windows: half a window (a periodic Hann window at 50 % overlap sums to one).
const HOP: usize = WINDOW / 2;

/// Spectral subtraction: the noise's power spectrum is the mean over the quietest windows of the
/// clip; each window's power (averaged over neighbouring bins) is lowered by `over_subtraction`
/// times it, never below `floor` of its own amplitude (so the noise is turned down, not cut into
/// "musical" tones).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Denoise {
    /// How many times the noise estimate is subtracted.
    pub over_subtraction: f32,
    /// The smallest gain a frequency bin of a window keeps, in (0, 1].
    pub floor: f32,
    /// Fraction of the clip's windows, the quietest, taken as noise.
    pub noise_fraction: f32,
}

impl Denoise {
    /// The noise subtracted once, each bin keeping at least 0.3 of its amplitude (-10 dB), the
    /// quietest tenth of the windows taken as noise: the best setting on the tuning set
    /// (`examples/front_end.rs`; subtracting twice, or keeping 0.5, did worse). The transcriber
    /// does not use it by default: it made whisper worse in brown noise at 10 dB.
    pub const MILD: Denoise = Denoise { over_subtraction: 1.0, floor: 0.3, noise_fraction: 0.1 };

    /// `samples` with the steady noise subtracted; clips shorter than four windows are returned
    /// as they are (too short to tell the noise from the speech).
    pub fn apply(&self, samples: &[f32]) -> Vec<f32> {
        if samples.len() < 4 * WINDOW {
            return samples.to_vec();
        }
        let fft = FftPlanner::<f32>::new().plan_fft_forward(WINDOW);
        let inverse = FftPlanner::<f32>::new().plan_fft_inverse(WINDOW);
        let window = hann();
        let spectra = analyse(samples, &window, &fft);
        let noise = self.noise_power(&spectra, samples.len());
        let mut output = vec![0.0_f32; spectra.len() * HOP + WINDOW];
        for (index, mut spectrum) in spectra.into_iter().enumerate() {
            let power = smoothed_power(&spectrum);
            for ((bin, power), noise_power) in spectrum.iter_mut().zip(power).zip(&noise) {
                let gain = if power > 0.0 {
                    (1.0 - self.over_subtraction * noise_power / power).max(0.0).sqrt().max(self.floor)
                } else {
                    self.floor
                };
                *bin *= gain;
            }
            inverse.process(&mut spectrum);
            let start = index * HOP;
            for (out, value) in output[start..start + WINDOW].iter_mut().zip(&spectrum) {
                *out += value.re / WINDOW as f32;
            }
        }
        output.drain(..HOP);
        output.truncate(samples.len());
        output
    }

    /// The mean power spectrum of the quietest [`Denoise::noise_fraction`] of the windows of
    /// `spectra` that lie wholly inside the clip of `samples` samples (at least one window).
    fn noise_power(&self, spectra: &[Vec<Complex32>], samples: usize) -> Vec<f32> {
        let energy = |spectrum: &Vec<Complex32>| spectrum.iter().map(|bin| bin.norm_sqr()).sum::<f32>();
        // Window i covers the clip's samples from (i - 1)·HOP to (i + 1)·HOP.
        let inside = 1..(samples / HOP).min(spectra.len());
        let mut order: Vec<(f32, usize)> =
            spectra[inside].iter().enumerate().map(|(offset, spectrum)| (energy(spectrum), offset + 1)).collect();
        order.sort_by(|left, right| left.0.total_cmp(&right.0));
        let count = ((order.len() as f32 * self.noise_fraction).round() as usize).clamp(1, order.len());
        let mut noise = vec![0.0_f32; WINDOW];
        for &(_, index) in &order[..count] {
            for (sum, bin) in noise.iter_mut().zip(&spectra[index]) {
                *sum += bin.norm_sqr() / count as f32;
            }
        }
        noise
    }
}

/// Bins on each side of a bin whose power is averaged with it before its gain is chosen: a
/// single window's power scatters around the noise's mean (exponentially), and a gain from it
/// alone would leave isolated bins of noise ringing ("musical noise").
const SMOOTHING_BINS: usize = 2;

/// The power of each bin of `spectrum`, averaged over [`SMOOTHING_BINS`] neighbours either side.
fn smoothed_power(spectrum: &[Complex32]) -> Vec<f32> {
    let power: Vec<f32> = spectrum.iter().map(|bin| bin.norm_sqr()).collect();
    (0..power.len())
        .map(|index| {
            let around = index.saturating_sub(SMOOTHING_BINS)..(index + SMOOTHING_BINS + 1).min(power.len());
            power[around.clone()].iter().sum::<f32>() / around.len() as f32
        })
        .collect()
}

/// A periodic Hann window of [`WINDOW`] samples.
fn hann() -> Vec<f32> {
    (0..WINDOW).map(|index| 0.5 - 0.5 * (2.0 * std::f32::consts::PI * index as f32 / WINDOW as f32).cos()).collect()
}

/// The spectra of `samples` in windows of [`WINDOW`] every [`HOP`] samples, the first window
/// starting half a window before the clip and the clip padded with zeros, so that the windows'
/// overlap-add gives every sample back.
fn analyse(samples: &[f32], window: &[f32], fft: &Arc<dyn Fft<f32>>) -> Vec<Vec<Complex32>> {
    let padded: Vec<f32> =
        std::iter::repeat_n(0.0, HOP).chain(samples.iter().copied()).chain(std::iter::repeat_n(0.0, WINDOW)).collect();
    let count = (samples.len() + HOP).div_ceil(HOP);
    (0..count)
        .map(|index| {
            let start = index * HOP;
            let mut spectrum: Vec<Complex32> = padded[start..start + WINDOW]
                .iter()
                .zip(window)
                .map(|(sample, weight)| Complex32::new(sample * weight, 0.0))
                .collect();
            fft.process(&mut spectrum);
            spectrum
        })
        .collect()
}
