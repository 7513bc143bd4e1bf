//! Synthetic session logs for the study benchmark: realistic in shape (a session start, per trial
//! proposals with 30-waypoint paths, safety verdicts, confirmations, sends, outcomes and marks,
//! the block's ratings), drawn from a seed.

use std::io::Write;
use std::path::Path;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::questionnaire::Questionnaire;
use crate::logs::session::{Event, ExecutionResult, Interface, RatingAnswer, RatingScope, Record, TrialMark, Waypoint};
use crate::pipeline::proposal::total_only;

/// Waypoints of each logged path.
const WAYPOINTS: usize = 30;

/// Writes `logs` session logs into `dir`: participants of four sessions each (one per
/// interface), `trials` trials per session. Returns the bytes written.
pub fn write_logs(dir: &Path, logs: usize, trials: u32, seed: u64) -> std::io::Result<u64> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let questionnaire = Questionnaire::default();
    let mut bytes = 0;
    for index in 0..logs {
        let participant = format!("P{:04}", index / Interface::ALL.len() + 1);
        let interface = Interface::ALL[index % Interface::ALL.len()];
        let mut text = Vec::new();
        for record in session(&mut rng, &participant, interface, trials, &questionnaire, index) {
            serde_json::to_writer(&mut text, &record)?;
            text.push(b'\n');
        }
        let path = dir.join(format!("{participant}_{}_{index:05}.jsonl", interface.id()));
        std::fs::File::create(path)?.write_all(&text)?;
        bytes += text.len() as u64;
    }
    Ok(bytes)
}

fn path(rng: &mut ChaCha8Rng) -> Vec<Waypoint> {
    (0..WAYPOINTS)
        .map(|at| {
            let along = at as f64 / (WAYPOINTS - 1) as f64;
            [0.4 + 0.1 * rng.random::<f64>(), -0.4 + 0.8 * along, 0.2 + 0.05 * rng.random::<f64>()]
        })
        .collect()
}

fn session(
    rng: &mut ChaCha8Rng,
    participant: &str,
    interface: Interface,
    trials: u32,
    questionnaire: &Questionnaire,
    index: usize,
) -> Vec<Record> {
    let mut events: Vec<(u64, u32, Event)> = vec![(
        0,
        1,
        Event::SessionStart {
            scene: "bartender".into(),
            tool_version: env!("CARGO_PKG_VERSION").into(),
            session_id: Some(format!("synthetic-{index}")),
        },
    )];
    let mut t_ms = 0;
    for trial in 1..=trials {
        events.push((t_ms, trial, Event::TrialStart));
        for iteration in 1..=rng.random_range(1..=3) {
            t_ms += rng.random_range(5_000..30_000);
            let (original, reshaped) = (path(rng), path(rng));
            let proposal = Event::Proposal {
                iteration,
                command: "stay further away from the crystal glasses".into(),
                original,
                reshaped,
                speed: Vec::new(),
                original_speed: Vec::new(),
                target: Some("crystal glasses".into()),
                similarity: Some(0.9),
                timing: total_only(40.0),
                unknown_target: None,
                notes: Vec::new(),
            };
            events.push((t_ms, trial, proposal));
            events.push((t_ms, trial, Event::Safety { ok: true, violations: Vec::new() }));
            events.push((t_ms + 2_000, trial, Event::Confirm { iteration }));
            events.push((t_ms + 2_100, trial, Event::Send { iteration, waypoints: WAYPOINTS }));
            let outcome = ExecutionResult::Succeeded { duration_ms: 4_000 };
            events.push((t_ms + 6_000, trial, Event::Outcome { result: outcome, executed: path(rng) }));
            t_ms += 6_000;
        }
        let result = if rng.random_bool(0.8) { TrialMark::Success } else { TrialMark::Failure };
        t_ms += 1_000;
        events.push((t_ms, trial, Event::TrialMarked { result }));
    }
    let [min, max] = questionnaire.scale;
    let answers = questionnaire
        .items
        .iter()
        .map(|item| RatingAnswer { item: item.id.clone(), value: rng.random_range(min..=max) });
    let ratings =
        Event::Ratings { scope: RatingScope::Block, scale_min: min, scale_max: max, answers: answers.collect() };
    events.push((t_ms + 30_000, trials, ratings));
    events.push((t_ms + 31_000, trials, Event::SessionEnd));
    records(participant, interface, events)
}

/// The records of `participant` on `interface`, one per `(t_ms, trial, event)`, all at one wall
/// time.
pub(crate) fn records(participant: &str, interface: Interface, events: Vec<(u64, u32, Event)>) -> Vec<Record> {
    events
        .into_iter()
        .map(|(t_ms, trial, event)| Record {
            t_ms,
            wall: "2026-05-04T09:30:00.000Z".into(),
            participant: participant.into(),
            interface,
            trial,
            event,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::{InvalidLogs, StudyTable, load_sessions};

    #[test]
    fn synthetic_logs_read_back_as_a_rated_study() {
        let dir = tempfile::tempdir().unwrap();
        write_logs(dir.path(), 8, 3, 1).unwrap();
        let loaded = load_sessions(dir.path(), InvalidLogs::Fail).unwrap();
        let table = StudyTable::from_sessions(&loaded.sessions);
        assert_eq!((table.sessions, table.marked_trials(), table.unmarked_trials), (8, 24, 0));
        assert_eq!(table.interfaces.len(), 4);
        assert_eq!(table.interfaces[0].stats.iterations.n, 2, "two participants per interface");
        assert_eq!(table.ratings.len(), 20, "five items on four interfaces");
    }
}
