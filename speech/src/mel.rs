//! Slaney-style mel filter bank, computed the way `librosa.filters.mel` does.
//!
//! Whisper's GGML file carries the filters of `librosa.filters.mel(sr=16000, n_fft=400,
//! n_mels=80)` (norm `"slaney"`, `htk=False`, fmin 0, fmax sr/2). They are computed here step for
//! step like librosa: float64 arithmetic, rounded to float32 where librosa stores into its
//! float32 weight matrix.

/// Hertz to mel on the Slaney scale (linear below 1 kHz, logarithmic above).
fn hz_to_mel(hz: f64) -> f64 {
    let f_sp = 200.0 / 3.0;
    let min_log_hz = 1000.0;
    let min_log_mel = min_log_hz / f_sp;
    let log_step = 6.4f64.ln() / 27.0;
    if hz >= min_log_hz { min_log_mel + (hz / min_log_hz).ln() / log_step } else { hz / f_sp }
}

/// Mel on the Slaney scale back to hertz.
fn mel_to_hz(mel: f64) -> f64 {
    let f_sp = 200.0 / 3.0;
    let min_log_hz = 1000.0;
    let min_log_mel = min_log_hz / f_sp;
    let log_step = 6.4f64.ln() / 27.0;
    if mel >= min_log_mel { min_log_hz * (log_step * (mel - min_log_mel)).exp() } else { f_sp * mel }
}

/// `numpy.linspace(start, stop, num)`, endpoint included.
fn linspace(start: f64, stop: f64, num: usize) -> Vec<f64> {
    let div = (num - 1) as f64;
    let step = (stop - start) / div;
    let mut values: Vec<f64> = (0..num).map(|i| i as f64 * step + start).collect();
    values[num - 1] = stop;
    values
}

/// The `n_mels × (n_fft / 2 + 1)` filter matrix, row-major, for `sample_rate` Hz.
pub fn slaney_mel_filters(sample_rate: u32, n_fft: usize, n_mels: usize) -> Vec<f32> {
    let n_bins = n_fft / 2 + 1;
    let sample_rate = f64::from(sample_rate);
    // numpy.fft.rfftfreq(n_fft, d=1/sr)
    let bin_width = 1.0 / (n_fft as f64 * (1.0 / sample_rate));
    let fft_freqs: Vec<f64> = (0..n_bins).map(|k| k as f64 * bin_width).collect();
    let mel_points = linspace(hz_to_mel(0.0), hz_to_mel(sample_rate / 2.0), n_mels + 2);
    let mel_freqs: Vec<f64> = mel_points.into_iter().map(mel_to_hz).collect();
    let freq_diffs: Vec<f64> = mel_freqs.windows(2).map(|pair| pair[1] - pair[0]).collect();

    let mut weights = vec![0f32; n_mels * n_bins];
    for mel in 0..n_mels {
        let enorm = 2.0 / (mel_freqs[mel + 2] - mel_freqs[mel]);
        for (bin, &freq) in fft_freqs.iter().enumerate() {
            let lower = -(mel_freqs[mel] - freq) / freq_diffs[mel];
            let upper = (mel_freqs[mel + 2] - freq) / freq_diffs[mel + 1];
            let triangle = lower.min(upper).max(0.0) as f32;
            weights[mel * n_bins + bin] = (f64::from(triangle) * enorm) as f32;
        }
    }
    weights
}
