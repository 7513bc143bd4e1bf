//! Study statistics: the paper's user-study table from a directory of session logs.
//!
//! Definitions (the Markdown export repeats them in its footnote):
//! - A **trial** is the set of records of one session log that carry the same `trial` number; trials
//!   of different logs are different trials even when their numbers match. It starts at its first
//!   record (the `trial_start`, or the `session_start` for the first trial).
//! - A trial is **marked** when it has a `trial_marked` record. Its *last* mark decides its result
//!   (so a coordinator can correct a wrong key press) and ends it; records after it are ignored.
//!   Unmarked trials (a session closed or crashed before the mark) are counted apart and enter no
//!   statistic.
//! - **Iterations** of a trial: the number of `proposal` records up to and including the last
//!   proposal that was confirmed (the accepted one); when none was confirmed, all its proposals.
//! - **Time** of a trial: from its start to its last mark, in seconds (monotonic clock).
//! - Per group (an interface; or one participant on one interface), over its marked trials:
//!   *trials*, *successes*, *average iterations* (mean iterations), *success rate %*
//!   (100 × successes / trials) and *average time (s)* (mean time).
//!
//! Input handling: [`load_sessions`] reads every `*.jsonl` file directly in the directory (not in
//! subdirectories). An unreadable or garbled log fails the export and is named, unless
//! [`InvalidLogs::Skip`] is chosen, which leaves it out and reports it; a truncated last line (a
//! crash mid-write) is never an error and is reported in [`SessionFile::truncated_tail`].

mod format;
mod markdown;
pub mod plan;
pub mod plot;
pub mod questionnaire;
mod ratings;
pub mod spread;
pub mod synthetic;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Serialize;

pub use ratings::{MissingBlock, RatingRow, RatingSet};
use spread::Spread;

use crate::logs::session::{
    BadLines, Event, Interface, RatingScope, SessionFile, SessionLogError, TrialMark, read_session_with,
};

/// What went wrong loading a study.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum StudyError {
    /// The sessions directory could not be listed.
    #[error("cannot list session logs in {dir}: {reason}")]
    ReadDir {
        /// The directory.
        dir: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The directory holds no `*.jsonl` file.
    #[error("no session logs (*.jsonl) in {dir}")]
    NoSessionLogs {
        /// The directory.
        dir: String,
    },
    /// A session log could not be read or is garbled.
    #[error(transparent)]
    Session(#[from] SessionLogError),
}

/// What to do with a session log that cannot be read or parsed.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InvalidLogs {
    /// Stop with an error naming the file.
    Fail,
    /// Leave out each line that is not a valid record (reported in the file's
    /// [`SessionFile::skipped_lines`]), and each file that cannot be read at all or does not start
    /// with its `session_start` (reported in [`LoadedSessions::skipped`]).
    Skip,
}

/// The session logs of a directory.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedSessions {
    /// The logs that were read, in file-name order, each session once.
    pub sessions: Vec<SessionFile>,
    /// The logs left out under [`InvalidLogs::Skip`], with the reason.
    pub skipped: Vec<SessionLogError>,
    /// Logs of a session already read from another file: `(left out, the file kept)`.
    pub duplicates: Vec<(PathBuf, PathBuf)>,
}

/// What identifies a session across copies of its log: its `session_id`, or for logs written
/// before ids existed, its participant, interface and start time.
pub fn session_key(session: &SessionFile) -> String {
    let first = session.records.first();
    match first.map(|record| &record.event) {
        Some(Event::SessionStart { session_id: Some(id), .. }) => id.clone(),
        _ => format!(
            "{}|{}|{}",
            session.participant,
            session.interface.id(),
            first.map_or("", |record| record.wall.as_str())
        ),
    }
}

/// Reads every `*.jsonl` file directly in `dir`.
pub fn load_sessions(dir: &Path, invalid: InvalidLogs) -> Result<LoadedSessions, StudyError> {
    let list_error =
        |error: std::io::Error| StudyError::ReadDir { dir: dir.display().to_string(), reason: error.to_string() };
    let mut paths = Vec::new();
    for entry in std::fs::read_dir(dir).map_err(list_error)? {
        let path = entry.map_err(list_error)?.path();
        if path.extension().is_some_and(|extension| extension == "jsonl") && path.is_file() {
            paths.push(path);
        }
    }
    if paths.is_empty() {
        return Err(StudyError::NoSessionLogs { dir: dir.display().to_string() });
    }
    paths.sort();
    let mut loaded = LoadedSessions { sessions: Vec::new(), skipped: Vec::new(), duplicates: Vec::new() };
    let mut seen: BTreeMap<String, PathBuf> = BTreeMap::new();
    for path in paths {
        let bad_lines = if invalid == InvalidLogs::Skip { BadLines::Skip } else { BadLines::Fail };
        match read_session_with(&path, bad_lines) {
            Ok(session) => match seen.get(&session_key(&session)) {
                Some(kept) => loaded.duplicates.push((session.path.clone(), kept.clone())),
                None => {
                    seen.insert(session_key(&session), session.path.clone());
                    loaded.sessions.push(session);
                }
            },
            Err(error) if invalid == InvalidLogs::Skip => loaded.skipped.push(error),
            Err(error) => return Err(error.into()),
        }
    }
    Ok(loaded)
}

/// One marked trial, as the statistics see it.
#[derive(Debug, Clone, PartialEq)]
pub struct TrialSummary {
    /// The log it came from.
    pub session: PathBuf,
    /// The participant.
    pub participant: String,
    /// The interface.
    pub interface: Interface,
    /// The trial number.
    pub trial: u32,
    /// The trial's (last) mark.
    pub mark: TrialMark,
    /// Proposals up to and including the accepted one (see the module docs).
    pub iterations: u32,
    /// From the trial's start to its mark, seconds.
    pub time_s: f64,
    /// The answers to the questionnaire asked after this trial, if one was.
    pub ratings: Option<RatingSet>,
}

/// The trials of one session: the marked ones, summarised, and how many were left unmarked.
#[derive(Debug, Clone, PartialEq)]
pub struct SessionTrials {
    /// The marked trials, by trial number.
    pub marked: Vec<TrialSummary>,
    /// The numbers of the trials without a mark.
    pub unmarked: Vec<u32>,
    /// The answers to the questionnaire asked after the block (the last one, if asked twice).
    pub block_ratings: Option<RatingSet>,
}

#[derive(Default)]
struct TrialState {
    start_ms: u64,
    proposals: u32,
    accepted: u32,
    mark: Option<(TrialMark, u64, u32)>,
    ratings: Option<RatingSet>,
}

/// Summarises the trials of one session log (definitions in the module docs).
pub fn session_trials(session: &SessionFile) -> SessionTrials {
    let mut trials: BTreeMap<u32, TrialState> = BTreeMap::new();
    let mut block_ratings = None;
    for record in &session.records {
        if let Event::Ratings { scope, scale_min, scale_max, answers } = &record.event {
            let set = RatingSet { scale: [*scale_min, *scale_max], answers: answers.clone() };
            match scope {
                RatingScope::Block => block_ratings = Some(set),
                RatingScope::Trial => trials.entry(record.trial).or_default().ratings = Some(set),
            }
            continue;
        }
        let state =
            trials.entry(record.trial).or_insert_with(|| TrialState { start_ms: record.t_ms, ..TrialState::default() });
        match &record.event {
            Event::Proposal { .. } => state.proposals += 1,
            Event::Confirm { .. } => state.accepted = state.proposals,
            Event::TrialMarked { result } => {
                let iterations = if state.accepted > 0 { state.accepted } else { state.proposals };
                state.mark = Some((*result, record.t_ms, iterations));
            }
            _ => {}
        }
    }
    let mut summary = SessionTrials { marked: Vec::new(), unmarked: Vec::new(), block_ratings };
    for (trial, state) in trials {
        match state.mark {
            Some((mark, marked_ms, iterations)) => summary.marked.push(TrialSummary {
                session: session.path.clone(),
                participant: session.participant.clone(),
                interface: session.interface,
                trial,
                mark,
                iterations,
                time_s: marked_ms.saturating_sub(state.start_ms) as f64 / 1000.0,
                ratings: state.ratings,
            }),
            None => summary.unmarked.push(trial),
        }
    }
    summary
}

/// The statistics of one group of marked trials.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stats {
    /// Marked trials.
    pub trials: usize,
    /// Trials marked a success.
    pub successes: usize,
    /// Mean iterations per trial.
    pub average_iterations: f64,
    /// 100 × successes / trials.
    pub success_rate_percent: f64,
    /// Mean time per trial, seconds.
    pub average_time_s: f64,
    /// The spread of iterations: across participants (each one's mean) in a per-interface row,
    /// across trials in a per-participant row.
    pub iterations: Spread,
    /// The spread of the time, seconds, across participants or trials as for `iterations`.
    pub time_s: Spread,
    /// The spread of the success rate %, across participants (each one's rate) or trials (0 or
    /// 100 each) as for `iterations`.
    pub success_percent: Spread,
}

impl Stats {
    /// The statistics of `trials`, spread across the trials; `None` when there are none.
    pub fn of<'a>(trials: impl IntoIterator<Item = &'a TrialSummary>) -> Option<Stats> {
        let trials: Vec<&TrialSummary> = trials.into_iter().collect();
        let values = |value: fn(&TrialSummary) -> f64| Spread::of(&trials.iter().map(|t| value(t)).collect::<Vec<_>>());
        let iterations = values(|trial| f64::from(trial.iterations))?;
        let time_s = values(|trial| trial.time_s)?;
        let success_percent = values(|trial| if trial.mark == TrialMark::Success { 100.0 } else { 0.0 })?;
        let count = trials.len();
        let successes = trials.iter().filter(|trial| trial.mark == TrialMark::Success).count();
        Some(Stats {
            trials: count,
            successes,
            average_iterations: iterations.mean,
            success_rate_percent: 100.0 * successes as f64 / count as f64,
            average_time_s: time_s.mean,
            iterations,
            time_s,
            success_percent,
        })
    }

    /// The statistics of `trials` with the spread taken across `participants` (their rows on
    /// the same interface): each participant counts once however many trials they did.
    fn across<'a>(trials: &[&TrialSummary], participants: impl Iterator<Item = &'a Stats> + Clone) -> Option<Stats> {
        let spread = |value: fn(&Stats) -> f64| Spread::of(&participants.clone().map(value).collect::<Vec<_>>());
        Some(Stats {
            iterations: spread(|stats| stats.average_iterations)?,
            time_s: spread(|stats| stats.average_time_s)?,
            success_percent: spread(|stats| stats.success_rate_percent)?,
            ..Stats::of(trials.iter().copied())?
        })
    }
}

/// One row of the per-interface table.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct InterfaceRow {
    /// The interface.
    pub interface: Interface,
    /// Its statistics.
    #[serde(flatten)]
    pub stats: Stats,
}

/// One row of the per-participant table: one participant on one interface.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParticipantRow {
    /// The participant.
    pub participant: String,
    /// The interface.
    pub interface: Interface,
    /// The statistics of this participant's trials on this interface.
    #[serde(flatten)]
    pub stats: Stats,
}

/// Trials left without a mark (a session closed or crashed before the mark), per participant and
/// interface: reported in every format, counted in no statistic.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnmarkedRow {
    /// The participant.
    pub participant: String,
    /// The interface.
    pub interface: Interface,
    /// How many trials were left unmarked.
    pub trials: usize,
    /// Their trial numbers, in log order.
    pub trial_numbers: Vec<u32>,
}

/// The study table: per interface (in the paper's order) and per participant.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct StudyTable {
    /// Session logs aggregated.
    pub sessions: usize,
    /// Trials without a mark, left out of every statistic.
    pub unmarked_trials: usize,
    /// The unmarked trials, per participant and interface.
    pub unmarked: Vec<UnmarkedRow>,
    /// One row per interface with marked trials: NL, Kinesthetic, Draw, Prog.
    pub interfaces: Vec<InterfaceRow>,
    /// One row per participant and interface, by participant id.
    pub participants: Vec<ParticipantRow>,
    /// The questionnaire's answers per interface and item, spread across participants.
    pub ratings: Vec<RatingRow>,
    /// The planned blocks without all their marked trials (see [`StudyTable::with_plan`]).
    pub missing: Vec<MissingBlock>,
    /// The questionnaire items answered, in the order first seen: the per-trial CSV's columns.
    #[serde(skip)]
    pub rating_items: Vec<String>,
    /// Every marked trial, in log order, with its ratings (the trial's own, else its block's).
    #[serde(skip)]
    pub trials: Vec<TrialSummary>,
}

impl StudyTable {
    /// Aggregates `sessions` (definitions in the module docs).
    pub fn from_sessions(sessions: &[SessionFile]) -> StudyTable {
        let mut unmarked: BTreeMap<(String, Interface), Vec<u32>> = BTreeMap::new();
        let mut trials = Vec::new();
        let mut session_ratings = Vec::new();
        for session in sessions {
            let mut summary = session_trials(session);
            session_ratings.push((session.participant.clone(), session.interface, summary.rating_sets()));
            summary.attach_block_ratings();
            if !summary.unmarked.is_empty() {
                let key = (session.participant.clone(), session.interface);
                unmarked.entry(key).or_default().extend(summary.unmarked);
            }
            trials.extend(summary.marked);
        }
        let unmarked: Vec<UnmarkedRow> = unmarked
            .into_iter()
            .map(|((participant, interface), numbers)| UnmarkedRow {
                participant,
                interface,
                trials: numbers.len(),
                trial_numbers: numbers,
            })
            .collect();
        let mut by_interface: BTreeMap<Interface, Vec<&TrialSummary>> = BTreeMap::new();
        let mut by_participant: BTreeMap<(&str, Interface), Vec<&TrialSummary>> = BTreeMap::new();
        for trial in &trials {
            by_interface.entry(trial.interface).or_default().push(trial);
            by_participant.entry((trial.participant.as_str(), trial.interface)).or_default().push(trial);
        }
        let participants: Vec<ParticipantRow> = by_participant
            .into_iter()
            .filter_map(|((participant, interface), group)| {
                Some(ParticipantRow { participant: participant.to_owned(), interface, stats: Stats::of(group)? })
            })
            .collect();
        let interfaces = by_interface
            .into_iter()
            .filter_map(|(interface, group)| {
                let rows = participants.iter().filter(|row| row.interface == interface).map(|row| &row.stats);
                Some(InterfaceRow { interface, stats: Stats::across(&group, rows)? })
            })
            .collect();
        StudyTable {
            sessions: sessions.len(),
            unmarked_trials: unmarked.iter().map(|row| row.trials).sum(),
            unmarked,
            interfaces,
            ratings: ratings::rating_rows(&session_ratings),
            participants,
            missing: Vec::new(),
            rating_items: ratings::item_ids(&session_ratings),
            trials,
        }
    }

    /// Whether no trial was marked: there is nothing to report.
    pub fn is_empty(&self) -> bool {
        self.interfaces.is_empty()
    }

    /// Marked trials over all interfaces.
    pub fn marked_trials(&self) -> usize {
        self.interfaces.iter().map(|row| row.stats.trials).sum()
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::logs::session::RatingAnswer;
    use crate::pipeline::proposal::total_only;

    /// A session log built by hand: `(t_ms, trial, event)` per record after the `session_start`.
    pub(crate) fn session(
        name: &str,
        participant: &str,
        interface: Interface,
        events: Vec<(u64, u32, Event)>,
    ) -> SessionFile {
        let start =
            (0, 1, Event::SessionStart { scene: "bartender".into(), tool_version: "0.1.0".into(), session_id: None });
        let records = synthetic::records(participant, interface, std::iter::once(start).chain(events).collect());
        SessionFile {
            path: PathBuf::from(name),
            participant: participant.into(),
            interface,
            scene: "bartender".into(),
            records,
            truncated_tail: None,
            skipped_lines: Vec::new(),
        }
    }

    fn proposal(iteration: u32) -> Event {
        Event::Proposal {
            iteration,
            command: "further from the glasses".into(),
            original: vec![[0.3, -0.2, 0.2], [0.5, 0.2, 0.2]],
            reshaped: vec![[0.3, -0.2, 0.2], [0.4, 0.1, 0.2], [0.5, 0.2, 0.2]],
            speed: Vec::new(),
            original_speed: Vec::new(),
            target: Some("crystal glasses".into()),
            similarity: Some(0.9),
            timing: total_only(0.0),
            unknown_target: None,
            notes: Vec::new(),
        }
    }

    /// A new, empty session log of P01 on NL in `dir`.
    fn new_log(dir: &Path) -> crate::logs::session::SessionLog {
        let info = crate::logs::session::SessionInfo {
            participant: "P01".into(),
            interface: Interface::Nl,
            first_trial: 1,
            scene: "bartender".into(),
        };
        crate::logs::session::SessionLog::create(dir, info).unwrap()
    }

    fn mark(result: TrialMark) -> Event {
        Event::TrialMarked { result }
    }

    /// Three sessions on two interfaces:
    /// - P01/nl trial 1: reject, then accept the 2nd proposal, success at 60 s → 2 iterations;
    ///   trial 2 (61 s..91 s): accept the 1st, one more unconfirmed proposal, success → 1, 30 s.
    /// - P02/nl trial 1: three proposals, none accepted, failure at 120 s → 3 iterations;
    ///   trial 2: unmarked.
    /// - P01/draw trial 1: accept the 1st, marked failure at 45 s then corrected to success at 50 s.
    pub(crate) fn three_sessions() -> Vec<SessionFile> {
        vec![
            session(
                "a.jsonl",
                "P01",
                Interface::Nl,
                vec![
                    (0, 1, Event::TrialStart),
                    (10_000, 1, proposal(1)),
                    (12_000, 1, Event::Reject { iteration: 1 }),
                    (20_000, 1, proposal(2)),
                    (22_000, 1, Event::Confirm { iteration: 2 }),
                    (23_000, 1, Event::Send { iteration: 2, waypoints: 3 }),
                    (60_000, 1, mark(TrialMark::Success)),
                    (61_000, 2, Event::TrialStart),
                    (70_000, 2, proposal(1)),
                    (71_000, 2, Event::Confirm { iteration: 1 }),
                    (80_000, 2, proposal(2)),
                    (91_000, 2, mark(TrialMark::Success)),
                    (92_000, 2, Event::SessionEnd),
                ],
            ),
            session(
                "b.jsonl",
                "P02",
                Interface::Nl,
                vec![
                    (0, 1, Event::TrialStart),
                    (5_000, 1, proposal(1)),
                    (6_000, 1, proposal(2)),
                    (7_000, 1, proposal(3)),
                    (120_000, 1, mark(TrialMark::Failure)),
                    (121_000, 2, Event::TrialStart),
                    (125_000, 2, proposal(1)),
                ],
            ),
            session(
                "c.jsonl",
                "P01",
                Interface::Draw,
                vec![
                    (0, 1, Event::TrialStart),
                    (8_000, 1, proposal(1)),
                    (9_000, 1, Event::Confirm { iteration: 1 }),
                    (45_000, 1, mark(TrialMark::Failure)),
                    (50_000, 1, mark(TrialMark::Success)),
                ],
            ),
        ]
    }

    /// P01 and P02 on NL: P01 rates the block, P02 each of its two trials.
    pub(crate) fn rated_sessions() -> Vec<SessionFile> {
        let rated = |scope, satisfied, easy| Event::Ratings {
            scope,
            scale_min: 1,
            scale_max: 5,
            answers: vec![
                RatingAnswer { item: "satisfied".into(), value: satisfied },
                RatingAnswer { item: "easy".into(), value: easy },
            ],
        };
        let trial = |t0: u64, trial: u32| vec![(t0, trial, proposal(1)), (t0 + 1_000, trial, mark(TrialMark::Success))];
        let p01 = [trial(1_000, 1), trial(5_000, 2), vec![(9_000, 2, rated(RatingScope::Block, 5, 4))]].concat();
        let p02 = [
            trial(1_000, 1),
            vec![(2_500, 1, rated(RatingScope::Trial, 3, 2))],
            trial(5_000, 2),
            vec![(6_500, 2, rated(RatingScope::Trial, 4, 4))],
        ]
        .concat();
        vec![session("a.jsonl", "P01", Interface::Nl, p01), session("b.jsonl", "P02", Interface::Nl, p02)]
    }

    /// The means of `stats`: trials, successes, iterations, success rate, time.
    fn means(stats: &Stats) -> (usize, usize, f64, f64, f64) {
        (stats.trials, stats.successes, stats.average_iterations, stats.success_rate_percent, stats.average_time_s)
    }

    #[test]
    fn iterations_count_proposals_up_to_the_accepted_one() {
        let trials = session_trials(&three_sessions()[0]);
        let iterations: Vec<u32> = trials.marked.iter().map(|trial| trial.iterations).collect();
        assert_eq!(iterations, [2, 1]);
        assert_eq!(trials.marked[1].time_s, 30.0);
    }

    #[test]
    fn the_per_interface_table_matches_the_hand_computed_answers() {
        let table = StudyTable::from_sessions(&three_sessions());
        assert_eq!(table.sessions, 3);
        assert_eq!(table.unmarked_trials, 1);
        assert_eq!(table.interfaces.len(), 2);
        assert_eq!(table.interfaces[0].interface, Interface::Nl);
        let nl = &table.interfaces[0].stats;
        assert_eq!((nl.trials, nl.successes), (3, 2));
        assert!((nl.average_iterations - 2.0).abs() < 1e-12);
        assert!((nl.success_rate_percent - 200.0 / 3.0).abs() < 1e-9);
        assert!((nl.average_time_s - 70.0).abs() < 1e-12);
        assert_eq!(table.interfaces[1].interface, Interface::Draw);
        assert_eq!(means(&table.interfaces[1].stats), (1, 1, 1.0, 100.0, 50.0));
        assert_eq!(table.marked_trials(), 4);
    }

    #[test]
    fn per_participant_rows_split_each_participant_by_interface() {
        let table = StudyTable::from_sessions(&three_sessions());
        let rows: Vec<(&str, Interface, _)> =
            table.participants.iter().map(|row| (row.participant.as_str(), row.interface, means(&row.stats))).collect();
        assert_eq!(
            rows,
            [
                ("P01", Interface::Nl, (2, 2, 1.5, 100.0, 45.0)),
                ("P01", Interface::Draw, (1, 1, 1.0, 100.0, 50.0)),
                ("P02", Interface::Nl, (1, 0, 3.0, 0.0, 120.0)),
            ]
        );
    }

    #[test]
    fn interface_rows_spread_across_participants_and_participant_rows_across_trials() {
        let table = StudyTable::from_sessions(&three_sessions());
        let nl = &table.interfaces[0].stats;
        // P01 averaged 1.5 iterations in 45 s (100 %), P02 3 in 120 s (0 %).
        assert_eq!((nl.iterations.n, nl.iterations.mean, nl.iterations.median), (2, 2.25, 2.25));
        assert!((nl.iterations.sd - 1.5 / 2f64.sqrt()).abs() < 1e-12);
        let half = 12.706 * nl.time_s.sd / 2f64.sqrt();
        assert!((nl.time_s.ci95_high - (82.5 + half)).abs() < 1e-9);
        assert_eq!(nl.success_percent.mean, 50.0);
        let p01 = &table.participants[0].stats;
        assert_eq!((p01.iterations.n, p01.iterations.sd, p01.time_s.median), (2, 2f64.sqrt() / 2.0, 45.0));
    }

    #[test]
    fn the_last_mark_of_a_trial_decides_it() {
        let trials = session_trials(&three_sessions()[2]);
        assert_eq!(trials.marked[0].mark, TrialMark::Success);
        assert_eq!(trials.marked[0].time_s, 50.0);
    }

    #[test]
    fn sessions_without_marks_give_an_empty_table() {
        let unmarked =
            session("d.jsonl", "P03", Interface::Prog, vec![(0, 1, Event::TrialStart), (10, 1, proposal(1))]);
        let table = StudyTable::from_sessions(&[unmarked]);
        assert!(table.is_empty());
        assert_eq!(table.unmarked_trials, 1);
    }

    #[test]
    fn a_directory_without_logs_is_an_error_naming_it() {
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("notes.txt"), "not a log").unwrap();
        let error = load_sessions(dir.path(), InvalidLogs::Fail).unwrap_err();
        assert_eq!(error, StudyError::NoSessionLogs { dir: dir.path().display().to_string() });
    }

    #[test]
    fn a_garbled_log_fails_the_load_or_is_skipped_and_reported() {
        let dir = tempfile::tempdir().unwrap();
        let good = new_log(dir.path());
        let garbled = dir.path().join("garbled.jsonl");
        std::fs::write(&garbled, "{\"t_ms\": oops\n{}\n").unwrap();

        let error = load_sessions(dir.path(), InvalidLogs::Fail).unwrap_err();
        assert!(error.to_string().contains("garbled.jsonl, line 1"), "{error}");

        let loaded = load_sessions(dir.path(), InvalidLogs::Skip).unwrap();
        assert_eq!(loaded.sessions.len(), 1);
        assert_eq!(loaded.sessions[0].path, good.path());
        assert_eq!(loaded.skipped.len(), 1);
        assert!(loaded.skipped[0].to_string().contains("garbled.jsonl"));
    }

    #[test]
    fn a_log_given_twice_is_counted_once_and_named() {
        let dir = tempfile::tempdir().unwrap();
        let log = new_log(dir.path());
        let original = log.path().to_owned();
        log.finish().unwrap();
        let copy = dir.path().join("z_copy.jsonl");
        std::fs::copy(&original, &copy).unwrap();
        let loaded = load_sessions(dir.path(), InvalidLogs::Fail).unwrap();
        assert_eq!(loaded.sessions.len(), 1);
        assert_eq!(loaded.duplicates, vec![(copy, original)]);
    }

    #[test]
    fn unmarked_trials_are_reported_per_participant_and_interface_in_every_format() {
        let table = StudyTable::from_sessions(&three_sessions());
        assert_eq!(
            table.unmarked,
            vec![UnmarkedRow {
                participant: "P02".into(),
                interface: Interface::Nl,
                trials: 1,
                trial_numbers: vec![2]
            }]
        );
        assert!(table.to_csv().ends_with(&format!("unmarked,P02,nl,1,,,,{}\n", ",".repeat(12))), "{}", table.to_csv());
        assert!(table.to_markdown().contains("## Unmarked trials (not counted)"));
        assert!(table.to_markdown().contains("| P02 | NL | 2 |"));
        let json: serde_json::Value = serde_json::from_str(&table.to_json()).unwrap();
        assert_eq!(json["unmarked"][0]["trial_numbers"][0], 2);
    }

    #[test]
    fn one_garbage_line_fails_the_log_or_is_skipped_alone_and_counted() {
        let dir = tempfile::tempdir().unwrap();
        let log = new_log(dir.path());
        let path = log.path().to_owned();
        log.finish().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let (first, rest) = text.split_once('\n').unwrap();
        std::fs::write(&path, format!("{first}\nnot json at all\n{rest}")).unwrap();

        let error = load_sessions(dir.path(), InvalidLogs::Fail).unwrap_err().to_string();
        assert!(error.contains("line 2"), "{error}");
        let loaded = load_sessions(dir.path(), InvalidLogs::Skip).unwrap();
        assert_eq!(loaded.sessions.len(), 1, "the log is kept");
        assert_eq!(loaded.sessions[0].skipped_lines.len(), 1);
        assert_eq!(loaded.sessions[0].skipped_lines[0].line, 2);
        assert_eq!(loaded.sessions[0].records.len(), 3, "session_start, trial_start and session_end remain");
    }
}
