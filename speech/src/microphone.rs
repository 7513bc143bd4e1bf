//! Push-to-talk microphone capture with cpal: start recording, stop, get 16 kHz mono samples.

use std::sync::{Arc, Mutex};

use cpal::traits::{DeviceTrait, HostTrait, StreamTrait};
use cpal::{FromSample, SizedSample};

use crate::SpeechError;
use crate::audio::to_whisper_format;

/// The names of the input devices of the default audio host.
pub fn input_device_names() -> Result<Vec<String>, SpeechError> {
    let host = cpal::default_host();
    let devices = match host.input_devices() {
        Ok(devices) => devices,
        Err(_) => return Ok(Vec::new()),
    };
    Ok(devices.filter_map(|device| device.name().ok()).collect())
}

/// An opened audio input device.
pub struct Microphone {
    device: cpal::Device,
    name: String,
    config: cpal::SupportedStreamConfig,
}

impl std::fmt::Debug for Microphone {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter.debug_struct("Microphone").field("name", &self.name).field("config", &self.config).finish()
    }
}

impl Microphone {
    /// Opens the input device called `name`, or the default input device when `name` is `None`.
    pub fn open(name: Option<&str>) -> Result<Self, SpeechError> {
        let host = cpal::default_host();
        let device = match name {
            None => host.default_input_device().ok_or(SpeechError::NoInputDevice)?,
            Some(wanted) => {
                let devices: Vec<cpal::Device> = host.input_devices().map(Iterator::collect).unwrap_or_default();
                let names: Vec<String> = devices.iter().filter_map(|device| device.name().ok()).collect();
                if names.is_empty() {
                    return Err(SpeechError::NoInputDevice);
                }
                devices
                    .into_iter()
                    .find(|device| device.name().map(|found| found == wanted).unwrap_or(false))
                    .ok_or_else(|| SpeechError::UnknownInputDevice { name: wanted.to_string(), available: names })?
            }
        };
        let name = device.name().unwrap_or_else(|_| "unnamed input device".to_string());
        let config = device
            .default_input_config()
            .map_err(|error| SpeechError::Microphone { device: name.clone(), detail: error.to_string() })?;
        Ok(Self { device, name, config })
    }

    /// The device's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// Starts recording; the returned handle's [`Recording::stop`] ends it.
    pub fn start(&self) -> Result<Recording, SpeechError> {
        let samples = Arc::new(Mutex::new(Vec::new()));
        let failure = Arc::new(Mutex::new(None));
        let config: cpal::StreamConfig = self.config.clone().into();
        let stream = match self.config.sample_format() {
            cpal::SampleFormat::F32 => self.build::<f32>(&config, &samples, &failure),
            cpal::SampleFormat::I16 => self.build::<i16>(&config, &samples, &failure),
            cpal::SampleFormat::U16 => self.build::<u16>(&config, &samples, &failure),
            cpal::SampleFormat::I32 => self.build::<i32>(&config, &samples, &failure),
            other => {
                return Err(SpeechError::Microphone {
                    device: self.name.clone(),
                    detail: format!("unsupported sample format {other}"),
                });
            }
        }?;
        stream
            .play()
            .map_err(|error| SpeechError::Microphone { device: self.name.clone(), detail: error.to_string() })?;
        Ok(Recording {
            stream,
            samples,
            failure,
            device: self.name.clone(),
            sample_rate: config.sample_rate.0,
            channels: config.channels,
        })
    }

    fn build<T>(
        &self,
        config: &cpal::StreamConfig,
        samples: &Arc<Mutex<Vec<f32>>>,
        failure: &Arc<Mutex<Option<String>>>,
    ) -> Result<cpal::Stream, SpeechError>
    where
        T: SizedSample,
        f32: FromSample<T>,
    {
        let sink = Arc::clone(samples);
        let errors = Arc::clone(failure);
        self.device
            .build_input_stream(
                config,
                move |data: &[T], _: &cpal::InputCallbackInfo| {
                    if let Ok(mut sink) = sink.lock() {
                        sink.extend(data.iter().map(|&sample| f32::from_sample_(sample)));
                    }
                },
                move |error| {
                    if let Ok(mut slot) = errors.lock() {
                        slot.get_or_insert_with(|| error.to_string());
                    }
                },
                None,
            )
            .map_err(|error| SpeechError::Microphone { device: self.name.clone(), detail: error.to_string() })
    }
}

/// A recording in progress.
pub struct Recording {
    stream: cpal::Stream,
    samples: Arc<Mutex<Vec<f32>>>,
    failure: Arc<Mutex<Option<String>>>,
    device: String,
    sample_rate: u32,
    channels: u16,
}

impl std::fmt::Debug for Recording {
    fn fmt(&self, formatter: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        formatter
            .debug_struct("Recording")
            .field("device", &self.device)
            .field("sample_rate", &self.sample_rate)
            .field("channels", &self.channels)
            .finish()
    }
}

impl Recording {
    /// The sample rate of [`Recording::take_new`]'s samples, in Hz.
    pub fn sample_rate(&self) -> u32 {
        self.sample_rate
    }

    /// The channel count of [`Recording::take_new`]'s samples.
    pub fn channels(&self) -> u16 {
        self.channels
    }

    /// The samples captured since the last call (or the start), interleaved at the device's rate
    /// and channel count, while recording goes on: hands-free listening reads them as they come.
    pub fn take_new(&self) -> Result<Vec<f32>, SpeechError> {
        if let Some(detail) = self.failure.lock().ok().and_then(|mut slot| slot.take()) {
            return Err(SpeechError::Microphone { device: self.device.clone(), detail });
        }
        let mut samples = self.samples.lock().map_err(|_| SpeechError::Microphone {
            device: self.device.clone(),
            detail: "the capture callback panicked".into(),
        })?;
        Ok(std::mem::take(&mut *samples))
    }

    /// Stops recording and returns what was heard as 16 kHz mono samples.
    pub fn stop(self) -> Result<Vec<f32>, SpeechError> {
        let Recording { stream, samples, failure, device, sample_rate, channels } = self;
        drop(stream);
        if let Some(detail) = failure.lock().ok().and_then(|mut slot| slot.take()) {
            return Err(SpeechError::Microphone { device, detail });
        }
        let samples = std::mem::take(&mut *samples.lock().map_err(|_| SpeechError::Microphone {
            device: device.clone(),
            detail: "the capture callback panicked".into(),
        })?);
        to_whisper_format(&samples, sample_rate, channels)
    }
}
