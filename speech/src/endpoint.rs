//! Hands-free capture: listening starts when speech starts and ends after a short silence
//! (endpointing), over a stream of 16 kHz mono samples from a microphone or a WAV file played in
//! real time. Frames of 20 ms are compared with the noise floor, which is tracked while nobody
//! speaks, so steady fan or motor noise does not count as speech.

use std::collections::VecDeque;

use serde::Serialize;

use crate::audio::WHISPER_SAMPLE_RATE;
use crate::transcriber::MAX_SPEECH_SECONDS;

/// Samples per analysis frame: 20 ms at 16 kHz.
pub const FRAME_SAMPLES: usize = 320;

/// Levels are never reported below this, in dBFS (digital silence has no logarithm).
pub const SILENCE_DBFS: f32 = -90.0;

/// How the endpointer tells speech from silence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndpointSettings {
    /// A frame this many dB above the noise floor is speech.
    pub speech_above_floor_db: f32,
    /// A frame below this level (dBFS) is silence, whatever the floor.
    pub absolute_floor_dbfs: f32,
    /// Speech lasting this long (seconds) starts an utterance; shorter clicks do not.
    pub start_seconds: f32,
    /// Silence lasting this long (seconds) after speech ends the utterance.
    pub end_silence_seconds: f32,
    /// Audio kept from before the start was detected (seconds), so the first sound is heard.
    pub pre_roll_seconds: f32,
    /// An utterance ends at this length (seconds) even without a pause.
    pub max_seconds: f32,
}

impl Default for EndpointSettings {
    fn default() -> Self {
        Self {
            speech_above_floor_db: 6.0,
            absolute_floor_dbfs: -55.0,
            start_seconds: 0.1,
            end_silence_seconds: 0.4,
            pre_roll_seconds: 0.3,
            max_seconds: MAX_SPEECH_SECONDS as f32,
        }
    }
}

/// Where hands-free listening is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
pub enum ListenState {
    /// Listening for speech to start.
    Waiting,
    /// Speech started; capturing until a pause.
    Speaking,
    /// The utterance ended (a pause after speech, or the length limit).
    Ended,
}

/// Finds one utterance in a stream of 16 kHz mono samples fed in pieces of any size.
#[derive(Debug, Clone)]
pub struct Endpointer {
    settings: EndpointSettings,
    state: ListenState,
    partial: Vec<f32>,
    pre_roll: VecDeque<f32>,
    utterance: Vec<f32>,
    noise_floor: Option<f32>,
    level_dbfs: f32,
    speech_run: usize,
    silence_run: usize,
    frames: usize,
    last_speech_frame: usize,
}

/// RMS of `frame` in dBFS, at least [`SILENCE_DBFS`].
pub fn level_dbfs(frame: &[f32]) -> f32 {
    let power = frame.iter().map(|sample| sample * sample).sum::<f32>() / frame.len().max(1) as f32;
    (10.0 * power.log10()).max(SILENCE_DBFS)
}

fn frames_in(seconds: f32) -> usize {
    (seconds * WHISPER_SAMPLE_RATE as f32 / FRAME_SAMPLES as f32).round().max(1.0) as usize
}

impl Endpointer {
    /// An endpointer waiting for speech.
    pub fn new(settings: EndpointSettings) -> Self {
        Self {
            settings,
            state: ListenState::Waiting,
            partial: Vec::with_capacity(FRAME_SAMPLES),
            pre_roll: VecDeque::new(),
            utterance: Vec::new(),
            noise_floor: None,
            level_dbfs: SILENCE_DBFS,
            speech_run: 0,
            silence_run: 0,
            frames: 0,
            last_speech_frame: 0,
        }
    }

    /// Feeds the next `samples` of the stream; returns the state after them. Samples after the end
    /// of the utterance are ignored.
    pub fn push(&mut self, samples: &[f32]) -> ListenState {
        for &sample in samples {
            if self.state == ListenState::Ended {
                break;
            }
            self.partial.push(sample);
            if self.partial.len() == FRAME_SAMPLES {
                let frame = std::mem::take(&mut self.partial);
                self.frame(&frame);
                self.partial = frame;
                self.partial.clear();
            }
        }
        self.state
    }

    fn frame(&mut self, frame: &[f32]) {
        self.frames += 1;
        self.level_dbfs = level_dbfs(frame);
        let floor = *self.noise_floor.get_or_insert(self.level_dbfs);
        let threshold = self.settings.absolute_floor_dbfs.max(floor + self.settings.speech_above_floor_db);
        let speech = self.level_dbfs > threshold;
        match self.state {
            ListenState::Waiting => {
                // The floor follows quieter frames at once and louder ones slowly (about 2 s).
                let next =
                    if self.level_dbfs < floor { self.level_dbfs } else { floor + 0.01 * (self.level_dbfs - floor) };
                self.noise_floor = Some(next);
                self.pre_roll.extend(frame);
                let keep = frames_in(self.settings.pre_roll_seconds) * FRAME_SAMPLES;
                while self.pre_roll.len() > keep {
                    self.pre_roll.pop_front();
                }
                self.speech_run = if speech { self.speech_run + 1 } else { 0 };
                if self.speech_run >= frames_in(self.settings.start_seconds) {
                    self.state = ListenState::Speaking;
                    self.utterance = self.pre_roll.drain(..).collect();
                    self.last_speech_frame = self.frames;
                }
            }
            ListenState::Speaking => {
                self.utterance.extend_from_slice(frame);
                if speech {
                    self.silence_run = 0;
                    self.last_speech_frame = self.frames;
                } else {
                    self.silence_run += 1;
                }
                let too_long = self.utterance.len() as f32 >= self.settings.max_seconds * WHISPER_SAMPLE_RATE as f32;
                if self.silence_run >= frames_in(self.settings.end_silence_seconds) || too_long {
                    self.state = ListenState::Ended;
                }
            }
            ListenState::Ended => {}
        }
    }

    /// The state after the samples fed so far.
    pub fn state(&self) -> ListenState {
        self.state
    }

    /// The level of the latest frame in dBFS, for a level meter.
    pub fn level_dbfs(&self) -> f32 {
        self.level_dbfs
    }

    /// The noise floor tracked so far in dBFS (`None` before the first frame).
    pub fn noise_floor_dbfs(&self) -> Option<f32> {
        self.noise_floor
    }

    /// Seconds of the stream analysed so far.
    pub fn seconds_heard(&self) -> f32 {
        (self.frames * FRAME_SAMPLES) as f32 / WHISPER_SAMPLE_RATE as f32
    }

    /// Seconds into the stream where the last speech frame ended (0 before any speech).
    pub fn last_speech_seconds(&self) -> f32 {
        (self.last_speech_frame * FRAME_SAMPLES) as f32 / WHISPER_SAMPLE_RATE as f32
    }

    /// The utterance captured so far: the pre-roll, the speech and the pause that ended it.
    pub fn utterance(&self) -> &[f32] {
        &self.utterance
    }

    /// Takes the utterance and waits for the next one (the noise floor is kept).
    pub fn take_utterance(&mut self) -> Vec<f32> {
        self.state = ListenState::Waiting;
        self.speech_run = 0;
        self.silence_run = 0;
        std::mem::take(&mut self.utterance)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tone(seconds: f32, amplitude: f32) -> Vec<f32> {
        let count = (seconds * WHISPER_SAMPLE_RATE as f32) as usize;
        (0..count).map(|index| amplitude * (index as f32 * 0.2).sin()).collect()
    }

    #[test]
    fn speech_between_silences_is_one_utterance_ended_by_the_pause() {
        let mut endpointer = Endpointer::new(EndpointSettings::default());
        assert_eq!(endpointer.push(&vec![0.0; 8_000]), ListenState::Waiting);
        assert_eq!(endpointer.push(&tone(1.0, 0.3)), ListenState::Speaking);
        assert!(endpointer.level_dbfs() > -20.0);
        assert_eq!(endpointer.push(&vec![0.0; 3_200]), ListenState::Speaking);
        assert_eq!(endpointer.push(&vec![0.0; 4_800]), ListenState::Ended);
        let ended_after_speech = endpointer.seconds_heard() - endpointer.last_speech_seconds();
        assert!((0.38..=0.42).contains(&ended_after_speech), "{ended_after_speech}");
        let utterance = endpointer.take_utterance();
        // The speech and the pause that ended it, after at most the 0.3 s pre-roll.
        assert!((16_000 + 6_400..=4_800 + 16_000 + 6_400).contains(&utterance.len()), "{}", utterance.len());
        assert_eq!(endpointer.state(), ListenState::Waiting);
    }

    #[test]
    fn steady_noise_and_short_clicks_never_start_an_utterance() {
        let mut endpointer = Endpointer::new(EndpointSettings::default());
        let hum: Vec<f32> = tone(3.0, 0.05);
        assert_eq!(endpointer.push(&hum), ListenState::Waiting);
        let mut click = tone(0.04, 0.8);
        click.extend(tone(0.5, 0.05));
        assert_eq!(endpointer.push(&click), ListenState::Waiting);
        assert_eq!(endpointer.push(&vec![0.0; 16_000]), ListenState::Waiting);
    }

    #[test]
    fn an_utterance_without_a_pause_ends_at_the_length_limit() {
        let settings = EndpointSettings { max_seconds: 2.0, ..EndpointSettings::default() };
        let mut endpointer = Endpointer::new(settings);
        endpointer.push(&vec![0.0; 1_600]);
        assert_eq!(endpointer.push(&tone(5.0, 0.3)), ListenState::Ended);
        assert!(endpointer.utterance().len() <= 2 * 16_000 + FRAME_SAMPLES);
    }
}
