//! Hands-free capture: listening starts when speech starts and ends after a short silence
//! (endpointing), over a stream of 16 kHz mono samples from a microphone or a WAV file played in
//! real time. Frames of 20 ms are compared with the noise floor (the mean level of the frames
//! without speech) plus a margin that grows with how much the noise level wanders, both tracked
//! while nobody speaks: steady fan or motor noise, and rumbling noise whose level jumps from frame
//! to frame, do not count as speech.

use std::collections::VecDeque;

use serde::Serialize;

use crate::audio::WHISPER_SAMPLE_RATE;
use crate::transcriber::MAX_SPEECH_SECONDS;

/// Samples per analysis frame: 20 ms at 16 kHz.
pub const FRAME_SAMPLES: usize = 320;

/// The weight of the latest noise frame in the noise floor once it is learnt (about 0.4 s).
const NOISE_RATE: f32 = 0.05;

/// Levels are never reported below this, in dBFS (digital silence has no logarithm).
pub const SILENCE_DBFS: f32 = -90.0;

/// How the endpointer tells speech from silence.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EndpointSettings {
    /// A frame this many dB above the noise floor, plus [`EndpointSettings::spread_factor`] times
    /// the noise level's mean deviation, is speech.
    pub speech_above_floor_db: f32,
    /// How many mean deviations of the noise level are added to the margin.
    pub spread_factor: f32,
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
            spread_factor: 1.0,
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
    noise_spread: f32,
    noise_frames: usize,
    previous_speech: bool,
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
            noise_spread: 0.0,
            noise_frames: 0,
            previous_speech: false,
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
        let margin = self.settings.speech_above_floor_db + self.settings.spread_factor * self.noise_spread;
        let threshold = self.settings.absolute_floor_dbfs.max(floor + margin);
        let speech = self.level_dbfs > threshold;
        match self.state {
            ListenState::Waiting => {
                if !speech {
                    self.learn_noise(floor);
                }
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
                // Speech lasts: a single loud frame in a pause is noise and does not end the pause.
                let speech_before = std::mem::replace(&mut self.previous_speech, speech);
                if speech && speech_before {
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

    /// Moves the noise floor and spread towards the latest frame's level: an average over all
    /// noise frames at first, then over about the last 0.4 s.
    fn learn_noise(&mut self, floor: f32) {
        self.noise_frames += 1;
        let rate = (1.0 / self.noise_frames as f32).max(NOISE_RATE);
        let deviation = (self.level_dbfs - floor).abs();
        self.noise_floor = Some(floor + rate * (self.level_dbfs - floor));
        self.noise_spread += rate * (deviation - self.noise_spread);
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
        self.previous_speech = false;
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

    /// Brown (random-walk) noise with RMS `rms`, from a fixed seed.
    fn brown_noise(count: usize, rms: f32) -> Vec<f32> {
        let mut state = 0x2545_f491_u32;
        let mut level = 0.0_f32;
        let walk: Vec<f32> = (0..count)
            .map(|_| {
                state ^= state << 13;
                state ^= state >> 17;
                state ^= state << 5;
                level = 0.995 * level + (state as f32 / u32::MAX as f32 - 0.5);
                level
            })
            .collect();
        let actual = (walk.iter().map(|sample| sample * sample).sum::<f32>() / count as f32).sqrt();
        walk.iter().map(|sample| sample * rms / actual).collect()
    }

    #[test]
    fn speech_in_brown_noise_at_10_db_ends_within_half_a_second_of_its_end() {
        // 1.5 s of "syllables" (a tone whose loudness rises and falls four times a second) in
        // brown noise 10 dB below the speech's RMS, with 1 s of noise before and after.
        let syllables: Vec<f32> = tone(1.5, 1.0)
            .iter()
            .enumerate()
            .map(|(index, sample)| sample * (index as f32 * std::f32::consts::TAU * 2.0 / 16_000.0).sin().abs())
            .collect();
        let speech_rms = (syllables.iter().map(|sample| sample * sample).sum::<f32>() / syllables.len() as f32).sqrt();
        let mut stream = vec![0.0; 16_000];
        stream.extend(&syllables);
        stream.extend(vec![0.0; 16_000]);
        let noise = brown_noise(stream.len(), speech_rms / 10.0_f32.powf(0.5));
        let noisy: Vec<f32> = stream.iter().zip(&noise).map(|(speech, noise)| speech + noise).collect();
        let mut endpointer = Endpointer::new(EndpointSettings::default());
        let mut ended = None;
        for (index, piece) in noisy.chunks(FRAME_SAMPLES).enumerate() {
            if endpointer.push(piece) == ListenState::Ended {
                ended = Some((index + 1) as f32 * FRAME_SAMPLES as f32 / 16_000.0);
                break;
            }
        }
        let ended = ended.expect("the utterance ends in the noise after it");
        assert!((2.5..=3.0).contains(&ended), "ended at {ended} s; speech ends at 2.5 s");
        assert!(endpointer.utterance().len() >= syllables.len());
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
