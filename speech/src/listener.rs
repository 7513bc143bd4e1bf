//! Hands-free listening over a stream of audio in its own format (a microphone's rate and
//! channels, or a WAV file's): an [`Endpointer`] finds each utterance on a cheap 16 kHz mono
//! view of the stream, and the utterance is then cut from the original samples and converted
//! properly ([`to_whisper_format`]), so whisper hears it as it would hear a recorded file.

use std::collections::VecDeque;

use crate::SpeechError;
use crate::audio::{WHISPER_SAMPLE_RATE, to_whisper_format};
use crate::endpoint::{EndpointSettings, Endpointer, FRAME_SAMPLES, ListenState};

/// Seconds of the stream kept before the pre-roll while nobody speaks.
const SPARE_SECONDS: f32 = 1.0;

/// Finds utterances in an interleaved stream at any rate and channel count.
#[derive(Debug, Clone)]
pub struct Listener {
    endpointer: Endpointer,
    settings: EndpointSettings,
    sample_rate: u32,
    channels: u16,
    /// Source samples (interleaved) not yet dropped; `kept_from` is the index of their first frame.
    kept: VecDeque<f32>,
    kept_from: u64,
    /// Source frames seen so far.
    frames_seen: u64,
    /// 16 kHz samples of the level view made so far, and those not yet fed as a whole frame.
    view_made: u64,
    view_pending: Vec<f32>,
}

impl Listener {
    /// A listener for interleaved audio with `channels` channels at `sample_rate` Hz.
    pub fn new(settings: EndpointSettings, sample_rate: u32, channels: u16) -> Result<Self, SpeechError> {
        if sample_rate == 0 || channels == 0 {
            return Err(SpeechError::BadAudioFormat {
                sample_rate,
                channels,
                detail: "a stream needs a positive rate and at least one channel".into(),
            });
        }
        Ok(Self {
            endpointer: Endpointer::new(settings),
            settings,
            sample_rate,
            channels,
            kept: VecDeque::new(),
            kept_from: 0,
            frames_seen: 0,
            view_made: 0,
            view_pending: Vec::with_capacity(FRAME_SAMPLES),
        })
    }

    /// Feeds the next interleaved `samples` (whole frames); returns each utterance that ended in
    /// them, as 16 kHz mono samples.
    pub fn push(&mut self, samples: &[f32]) -> Result<Vec<Vec<f32>>, SpeechError> {
        let channels = usize::from(self.channels);
        let mut utterances = Vec::new();
        for frame in samples.chunks_exact(channels) {
            self.kept.extend(frame);
            self.frames_seen += 1;
            // The level view takes the source frame nearest to each 16 kHz instant.
            let mono = frame.iter().sum::<f32>() / channels as f32;
            while self.view_made * u64::from(self.sample_rate) < self.frames_seen * u64::from(WHISPER_SAMPLE_RATE) {
                self.view_pending.push(mono);
                self.view_made += 1;
                if self.view_pending.len() == FRAME_SAMPLES {
                    let view = std::mem::take(&mut self.view_pending);
                    if self.endpointer.push(&view) == ListenState::Ended {
                        utterances.push(self.cut_utterance()?);
                    }
                    self.view_pending = view;
                    self.view_pending.clear();
                }
            }
        }
        if self.endpointer.state() == ListenState::Waiting {
            self.drop_old();
        }
        Ok(utterances)
    }

    /// Ends the stream: the utterance in progress, if speech started, as 16 kHz mono samples.
    pub fn finish(&mut self) -> Result<Option<Vec<f32>>, SpeechError> {
        match self.endpointer.state() {
            ListenState::Waiting => Ok(None),
            ListenState::Speaking | ListenState::Ended => self.cut_utterance().map(Some),
        }
    }

    /// The endpointer's state.
    pub fn state(&self) -> ListenState {
        self.endpointer.state()
    }

    /// The latest level in dBFS, for a level meter.
    pub fn level_dbfs(&self) -> f32 {
        self.endpointer.level_dbfs()
    }

    /// The source frame index of 16 kHz instant `sample` of the level view.
    fn source_frame(&self, sample: u64) -> u64 {
        sample * u64::from(self.sample_rate) / u64::from(WHISPER_SAMPLE_RATE)
    }

    /// Cuts the endpointer's utterance out of the kept source samples, converts it and lets the
    /// endpointer wait for the next one.
    fn cut_utterance(&mut self) -> Result<Vec<f32>, SpeechError> {
        let end = (self.endpointer.seconds_heard() * WHISPER_SAMPLE_RATE as f32).round() as u64;
        let length = self.endpointer.take_utterance().len() as u64;
        let (first, last) = (self.source_frame(end.saturating_sub(length)), self.source_frame(end));
        let channels = usize::from(self.channels);
        let from = first.saturating_sub(self.kept_from) as usize * channels;
        let to = (last.saturating_sub(self.kept_from) as usize * channels).min(self.kept.len());
        let interleaved: Vec<f32> = self.kept.range(from.min(to)..to).copied().collect();
        to_whisper_format(&interleaved, self.sample_rate, self.channels)
    }

    /// Drops source samples older than the pre-roll and a spare second.
    fn drop_old(&mut self) {
        let keep_seconds = self.settings.pre_roll_seconds + SPARE_SECONDS;
        let keep_frames = (keep_seconds * self.sample_rate as f32) as u64;
        let oldest = self.frames_seen.saturating_sub(keep_frames);
        let channels = usize::from(self.channels);
        while self.kept_from < oldest && self.kept.len() >= channels {
            self.kept.drain(..channels);
            self.kept_from += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `seconds` of a 300 Hz tone at `rate` Hz on `channels` channels, interleaved.
    fn tone(seconds: f32, rate: u32, channels: u16) -> Vec<f32> {
        let frames = (seconds * rate as f32) as usize;
        let mono = (0..frames).map(|index| 0.3 * (index as f32 * 300.0 * std::f32::consts::TAU / rate as f32).sin());
        mono.flat_map(|sample| std::iter::repeat_n(sample, usize::from(channels))).collect()
    }

    #[test]
    fn an_utterance_in_a_stereo_stream_comes_out_as_16_khz_mono_speech_and_pause() {
        let (rate, channels) = (22_050, 2);
        let mut listener = Listener::new(EndpointSettings::default(), rate, channels).unwrap();
        let silence = vec![0.0; (rate as usize) * usize::from(channels)];
        let mut stream = silence.clone();
        stream.extend(tone(1.5, rate, channels));
        stream.extend(&silence);
        let mut utterances = Vec::new();
        for piece in stream.chunks(882) {
            utterances.extend(listener.push(piece).unwrap());
        }
        assert_eq!(utterances.len(), 1);
        let seconds = utterances[0].len() as f32 / 16_000.0;
        // 1.5 s of tone, the 0.4 s pause that ended it and at most the 0.3 s pre-roll.
        assert!((1.85..=2.25).contains(&seconds), "{seconds}");
        assert_eq!(listener.state(), ListenState::Waiting);
        assert!(listener.kept.len() <= (1.3 * rate as f32) as usize * usize::from(channels) + 882);
    }

    #[test]
    fn a_stream_that_ends_while_speaking_gives_what_was_said() {
        let mut listener = Listener::new(EndpointSettings::default(), 16_000, 1).unwrap();
        listener.push(&vec![0.0; 8_000]).unwrap();
        assert!(listener.push(&tone(1.0, 16_000, 1)).unwrap().is_empty());
        assert_eq!(listener.state(), ListenState::Speaking);
        let utterance = listener.finish().unwrap().unwrap();
        assert!(utterance.len() >= 16_000, "{}", utterance.len());
        assert!(Listener::new(EndpointSettings::default(), 0, 1).is_err());
    }
}
