//! Hands-free capture on the tuning recordings, streamed in 20 ms pieces as a microphone delivers
//! them: every command is captured whole and ended within 0.5 s of its last sound. The held-out
//! set is measured by `sayshape bench speech --recordings recordings/heldout` (README), not gated
//! here: nothing is tuned on it.

use std::path::Path;

use speech::benchmark::endpointing;
use speech::endpoint::EndpointSettings;
use speech::evaluation::RecordingSet;

#[test]
fn every_tuning_set_command_is_captured_whole_and_ended_within_half_a_second() {
    let set = RecordingSet::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("../recordings")).unwrap();
    let report = endpointing(&set, EndpointSettings::default()).unwrap();
    let missed: Vec<_> = report.per_clip.iter().filter(|clip| !clip.holds_all_speech).collect();
    assert!(missed.is_empty(), "not captured whole: {missed:#?}");
    assert!(report.added_max_seconds <= 0.5, "endpointing adds up to {:.2} s", report.added_max_seconds);
}
