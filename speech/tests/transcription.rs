//! Transcription with tiny.en (through the model store) on the committed recordings set.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use speech::evaluation::{RecordingSet, evaluate};
use speech::{SpeechError, Transcriber, TranscriberOptions, ensure_tiny_en_ggml, load_wav};

fn model() -> &'static Path {
    static MODEL: OnceLock<PathBuf> = OnceLock::new();
    MODEL.get_or_init(|| {
        let store = model_store::ModelStore::open_default().expect("model store opens");
        ensure_tiny_en_ggml(&store).expect("tiny.en is available as GGML")
    })
}

fn recordings() -> RecordingSet {
    RecordingSet::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../recordings")).unwrap()
}

fn transcriber() -> Transcriber {
    Transcriber::load(model(), TranscriberOptions::default()).unwrap()
}

/// Issue 6 asks for WER ≤ 10 % and ≥ 95 % correct targets with scene awareness. Measured on the
/// committed set with the defaults and the store's `q8_0` file: WER 9.0 % (19 of 211 words),
/// targets 97.2 % (35 of 36), against WER 25.1 % and 66.7 % for bare whisper on the full window
/// (f16 matrices: 8.5 % and 97.2 %).
#[test]
fn recordings_set_meets_the_accuracy_goal_with_scene_awareness() {
    let set = recordings();
    assert!(set.clips.len() >= 30, "only {} clips", set.clips.len());
    let evaluation = evaluate(&mut transcriber(), &set, TranscriberOptions::default()).unwrap();
    let misses: Vec<_> = evaluation
        .clips
        .iter()
        .filter(|clip| clip.word_errors > 0 || clip.found_target != clip.expected_target)
        .map(|clip| {
            format!("{}: {:?} → {:?} ({:?})", clip.file.display(), clip.reference, clip.text, clip.found_target)
        })
        .collect();
    assert!(evaluation.word_error_rate <= 0.10, "WER {:.3}; misses: {misses:#?}", evaluation.word_error_rate);
    assert!(evaluation.target_accuracy >= 0.95, "targets {:.3}; misses: {misses:#?}", evaluation.target_accuracy);
}

#[test]
fn resampled_stereo_copy_of_a_recording_transcribes_like_the_original() {
    let set = recordings();
    let clip = &set.clips[1];
    let original = load_wav(&set.path(clip)).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let copy = dir.path().join("stereo_44k.wav");
    let spec = hound::WavSpec {
        channels: 2,
        sample_rate: 44_100,
        bits_per_sample: 24,
        sample_format: hound::SampleFormat::Int,
    };
    let mut writer = hound::WavWriter::create(&copy, spec).unwrap();
    // Linear interpolation to 44.1 kHz, the same signal on both channels.
    let count = original.len() * 44_100 / 16_000;
    for index in 0..count {
        let position = index as f64 * 16_000.0 / 44_100.0;
        let (left, fraction) = (position as usize, position.fract() as f32);
        let next = original.get(left + 1).copied().unwrap_or(0.0);
        let value = original[left] * (1.0 - fraction) + next * fraction;
        let scaled = (value * 8_388_607.0) as i32;
        writer.write_sample(scaled).unwrap();
        writer.write_sample(scaled).unwrap();
    }
    writer.finalize().unwrap();

    let mut transcriber = transcriber();
    let labels = set.labels(&clip.scene);
    let from_original = transcriber.transcribe_file(&set.path(clip), labels).unwrap();
    let from_copy = transcriber.transcribe_file(&copy, labels).unwrap();
    assert_eq!(from_copy.text, from_original.text);
    assert_eq!(from_copy.target, clip.target);
}

#[test]
fn a_command_transcribes_the_same_whatever_was_transcribed_before() {
    let set = recordings();
    let mut transcriber = transcriber();
    let clip = |name: &str| set.clips.iter().find(|clip| clip.file == Path::new(name)).unwrap();
    // cmd14 needs whisper's temperature fallback, which samples.
    let (first, other) = (clip("cmd14.wav"), clip("cmd20.wav"));
    let before = transcriber.transcribe_file(&set.path(first), set.labels(&first.scene)).unwrap();
    transcriber.transcribe_file(&set.path(other), set.labels(&other.scene)).unwrap();
    let after = transcriber.transcribe_file(&set.path(first), set.labels(&first.scene)).unwrap();
    assert_eq!(after.heard, before.heard);
}

#[test]
fn pure_silence_is_no_speech_heard() {
    let error = transcriber().transcribe(&vec![0.0; 3 * 16_000], &[]).unwrap_err();
    assert!(matches!(error, SpeechError::NoSpeech));
    assert_eq!(error.to_string(), "no speech heard");
}

#[test]
fn speech_longer_than_30_seconds_is_refused() {
    let set = recordings();
    let mut long = Vec::new();
    for clip in set.clips.iter().take(14) {
        long.extend(load_wav(&set.path(clip)).unwrap());
    }
    assert!(long.len() > 31 * 16_000);
    let error = transcriber().transcribe(&long, &[]).unwrap_err();
    assert!(matches!(error, SpeechError::TooLong { max_seconds: 30, .. }), "{error:?}");
}

#[test]
fn transcript_reports_heard_text_corrections_and_timing_as_json() {
    let set = recordings();
    let clip = set.clips.iter().find(|clip| clip.file == Path::new("cmd02.wav")).unwrap();
    let transcript = transcriber().transcribe_file(&set.path(clip), set.labels(&clip.scene)).unwrap();
    assert_eq!(transcript.target.as_deref(), Some("wine bottle"));
    let json = serde_json::to_value(&transcript).unwrap();
    for field in ["text", "heard", "corrections", "timing_ms", "target"] {
        assert!(json.get(field).is_some(), "no {field} in {json}");
    }
    assert!(transcript.timing_ms > 0.0);
}
