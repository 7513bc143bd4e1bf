//! Headless scripts: a TOML file of operator steps, replayed through the console's own app state
//! machine (the same [`Action`]s the keys produce) with the real services, the session log and
//! the Rerun recording.
//!
//! ```toml
//! participant = "P01"        # written to the session log
//! interface = "nl"           # nl, prog, draw or kinesthetic; the steps must suit it
//! scene = "../../scenes/bartender.toml"   # optional, relative to the script; the demo scene if omitted
//! first_trial = 1            # optional
//!
//! [[step]]
//! do = "type"                # type a command and press Enter; waits for the proposal
//! text = "stay further away from the crystal glasses"
//!
//! [[step]]
//! do = "speak"               # push-to-talk with a recorded WAV (relative to the script); the
//! file = "../cmd03.wav"      # transcript goes into the command line and is submitted, unless
//!                            # it is not confident enough: then "did you say …?" waits for a
//!                            # did_you_say step. `hands_free = true` streams the file through
//!                            # the hands-free listener instead (one talk key press; the capture
//!                            # starts on speech and ends after its pause)
//!
//! [[step]]
//! do = "did_you_say"         # answer "did you say …?": "confirm" reshapes the transcript as it
//! answer = "edit"            # is (waits for the proposal), "edit" submits `text` instead,
//! text = "move closer to the bottle"   # "repeat" speaks `file` again, "discard" drops it
//!
//! [[step]]
//! do = "set_weights"         # prog: set the CHOMP cost weights and optimise (like Enter);
//! target = "crystal glasses" # waits for the proposal. `target` (a scene label, default the
//! distance = 1.5             # first object) is what `distance` is about: positive further,
//! back = 0.5                 # negative closer; `left`, `right`, `front`, `back` pull the path
//!                            # towards the operator's side; every weight defaults to 0
//!
//! [[step]]
//! do = "draw"                # draw: press the mouse at the first point, drag through the
//! points = [[0.42, -0.42], [0.33, 0.0], [0.55, 0.42]]   # others, release; table [x, y] in
//!                            # metres (world frame); waits for the proposal
//!
//! [[step]]
//! do = "guide"               # kinesthetic: the simulated hand takes the arm to the first
//! points = [[0.42, -0.42, 0.20], [0.33, 0.0, 0.25], [0.55, 0.42, 0.20]]   # point; then the
//!                            # console records /joint_states while the hand pushes the arm
//!                            # through the others ([x, y, z], metres), stops recording and
//!                            # waits for the proposal of the recorded path
//!
//! [[step]]
//! do = "expect_target"       # the pending proposal is about this scene object
//! object = "crystal glasses"
//!
//! [[step]]
//! do = "pick_target"         # the pending proposal named an object the scene does not have:
//! object = "wine bottle"     # say which scene object was meant; waits for the new proposal
//!
//! [[step]]
//! do = "expect_safety"       # the pending proposal's safety check: "ok" or "violation"
//! result = "ok"
//!
//! [[step]]
//! do = "confirm"             # also "reject", "undo", "redo"
//!
//! [[step]]
//! do = "wait_outcome"        # waits for the execution to end; expect: succeeded (default),
//! expect = "succeeded"       # cancelled, failed or refused
//!
//! [[step]]
//! do = "mark"                # the coordinator's mark: "success" or "failure"; the next trial starts
//! result = "success"
//!
//! [[step]]
//! do = "rate"                # the participant answers the questionnaire, every item once
//! answers = { satisfied = 4, easy = 5, safe = 4, natural = 3, predictable = 4 }
//! ```
//!
//! The questionnaire is the paper's five items on 1–5 unless the script names a study file
//! (`study = "plan.toml"`, relative to the script, the plan `sayshape study plan` writes).
//!
//! `type` and `speak` need the nl interface, `set_weights` prog, `draw` draw and `guide`
//! kinesthetic; a script that mixes them is refused when it is read. So is a script over its
//! bounds: more than [`MAX_SCRIPT_BYTES`] or [`MAX_SCRIPT_STEPS`], a `type` text over
//! [`MAX_COMMAND_CHARS`](reshaper::limits::MAX_COMMAND_CHARS) characters, a stroke or guided path
//! over [`MAX_STEP_POINTS`], a coordinate beyond ±[`MAX_COORDINATE_M`] m or a weight beyond
//! ±[`WEIGHT_LIMIT`] (what the keys can set). A step whose expectation is not met stops the script
//! with a [`StepFailed`] naming the step number (from 1), what was expected and what was seen.

#[cfg(test)]
mod fuzz;
mod player;

use std::path::{Path, PathBuf};

use reshaper::limits::{CommandTooLong, check_command, read_text, readable_number};
use reshaper::scene::MAX_COORDINATE_M;
use serde::Deserialize;

use crate::core::state::WEIGHT_LIMIT;
use crate::logs::session::Interface;

pub use player::run;

/// The largest script file read (bytes): 256 KiB, a hundred times the committed scripts.
pub const MAX_SCRIPT_BYTES: u64 = 256 << 10;
/// The most steps a script may have.
pub const MAX_SCRIPT_STEPS: usize = 1_000;
/// The most points a `draw` or `guide` step may give.
pub const MAX_STEP_POINTS: usize = 500;

/// A headless script, as read from its TOML file.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Script {
    /// The participant's id.
    pub participant: String,
    /// The interface under test.
    pub interface: Interface,
    /// The scene file, relative to the script; the demo scene when omitted.
    pub scene: Option<PathBuf>,
    /// The first trial's number.
    #[serde(default = "first_trial")]
    pub first_trial: u32,
    /// The study file whose questionnaire `rate` steps answer, relative to the script.
    pub study: Option<PathBuf>,
    /// The operator's steps, in order.
    #[serde(rename = "step", default)]
    pub steps: Vec<Step>,
}

fn first_trial() -> u32 {
    1
}

/// The safety result a step expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SafetyExpectation {
    /// No violation.
    Ok,
    /// At least one violation.
    Violation,
}

/// The execution outcome a step expects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OutcomeExpectation {
    /// The robot reached the goal.
    #[default]
    Succeeded,
    /// The execution was cancelled.
    Cancelled,
    /// The robot or the link failed.
    Failed,
    /// The last safety check refused the path.
    Refused,
}

/// A script's answer to "did you say …?".
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DidYouSayAnswer {
    /// Reshape the transcript as it is.
    Confirm,
    /// Submit the step's `text` instead.
    Edit,
    /// Listen again, to the step's `file`.
    Repeat,
    /// Drop the transcript.
    Discard,
}

/// The coordinator's mark.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum MarkExpectation {
    /// The trial succeeded.
    Success,
    /// The trial failed.
    Failure,
}

/// One operator step.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(tag = "do", rename_all = "snake_case", deny_unknown_fields)]
pub enum Step {
    /// Type a command and submit it; waits for the proposal.
    Type {
        /// The command.
        text: String,
    },
    /// Push-to-talk with a WAV file (or, `hands_free`, the file streamed through the hands-free
    /// listener); the transcript is submitted unless "did you say …?" asks; waits for the proposal.
    Speak {
        /// The WAV file, relative to the script.
        file: PathBuf,
        /// Stream the file as a microphone would deliver it: one talk key press, the capture
        /// starts on speech and ends after its pause.
        #[serde(default)]
        hands_free: bool,
    },
    /// Prog: set the cost weights and optimise; waits for the proposal.
    SetWeights {
        /// The scene object the distance weight is about; the scene's first object if omitted.
        #[serde(default)]
        target: Option<String>,
        /// Positive: further from the target; negative: closer.
        #[serde(default)]
        distance: f64,
        /// Pull towards the operator's left.
        #[serde(default)]
        left: f64,
        /// Pull towards the operator's right.
        #[serde(default)]
        right: f64,
        /// Pull towards the operator's front.
        #[serde(default)]
        front: f64,
        /// Pull towards the operator's back.
        #[serde(default)]
        back: f64,
    },
    /// Draw: a stroke through table points `[x, y]` (m), released at the last; waits for the
    /// proposal.
    Draw {
        /// The stroke's points, in drawing order.
        points: Vec<[f64; 2]>,
    },
    /// Kinesthetic: the simulated hand takes the arm to the first point, then pushes it through
    /// the others (`[x, y, z]`, m) while `/joint_states` is recorded; waits for the proposal.
    Guide {
        /// The hand's points, in order.
        points: Vec<[f64; 3]>,
    },
    /// The pending proposal is about `object`.
    ExpectTarget {
        /// The scene object's label.
        object: String,
    },
    /// The pending proposal named an object the scene does not have: it is about `object`
    /// instead; waits for the new proposal.
    PickTarget {
        /// The scene object's label.
        object: String,
    },
    /// The pending proposal's safety check gives `result`.
    ExpectSafety {
        /// `ok` or `violation`.
        result: SafetyExpectation,
    },
    /// Confirm the pending proposal (it is sent to the robot).
    Confirm,
    /// Reject the pending proposal.
    Reject,
    /// Go back to the previous accepted path.
    Undo,
    /// Go forward to the path that was undone.
    Redo,
    /// Wait for the running execution to end with `expect`.
    WaitOutcome {
        /// The outcome expected.
        #[serde(default)]
        expect: OutcomeExpectation,
    },
    /// Answer "did you say …?" about the low-confidence transcript of the last `speak`.
    DidYouSay {
        /// The answer.
        answer: DidYouSayAnswer,
        /// `edit`: the command submitted instead of the transcript.
        #[serde(default)]
        text: Option<String>,
        /// `repeat`: the WAV file heard this time, relative to the script.
        #[serde(default)]
        file: Option<PathBuf>,
        /// Answer only if the console asks: when the transcript was sure enough to be submitted
        /// (whisper.cpp's kernels differ by CPU, and so does a borderline word's confidence), the
        /// step passes and its proposal stands.
        #[serde(default)]
        if_asked: bool,
    },
    /// Mark the trial.
    Mark {
        /// `success` or `failure`.
        result: MarkExpectation,
    },
    /// Answer the questionnaire.
    Rate {
        /// One answer per item id.
        answers: std::collections::BTreeMap<String, u8>,
    },
}

impl Step {
    /// The step's name as written in the script.
    pub fn name(&self) -> &'static str {
        match self {
            Step::Type { .. } => "type",
            Step::Speak { .. } => "speak",
            Step::SetWeights { .. } => "set_weights",
            Step::Draw { .. } => "draw",
            Step::Guide { .. } => "guide",
            Step::ExpectTarget { .. } => "expect_target",
            Step::PickTarget { .. } => "pick_target",
            Step::ExpectSafety { .. } => "expect_safety",
            Step::Confirm => "confirm",
            Step::Reject => "reject",
            Step::Undo => "undo",
            Step::Redo => "redo",
            Step::WaitOutcome { .. } => "wait_outcome",
            Step::Mark { .. } => "mark",
            Step::DidYouSay { .. } => "did_you_say",
            Step::Rate { .. } => "rate",
        }
    }
}

impl Step {
    /// The interface the step belongs to; `None` for the steps every interface has.
    pub fn interface(&self) -> Option<Interface> {
        match self {
            Step::Type { .. } | Step::Speak { .. } | Step::DidYouSay { .. } => Some(Interface::Nl),
            Step::SetWeights { .. } => Some(Interface::Prog),
            Step::Draw { .. } => Some(Interface::Draw),
            Step::Guide { .. } => Some(Interface::Kinesthetic),
            _ => None,
        }
    }
}

/// Why a script could not be read.
#[derive(Debug, thiserror::Error)]
pub enum ScriptError {
    /// The file could not be read.
    #[error("cannot read the script {path}: {reason}")]
    Read {
        /// The script file.
        path: String,
        /// The operating system's reason.
        reason: String,
    },
    /// The file is not a valid script.
    #[error("{path} is not a valid script: {reason}")]
    Parse {
        /// The script file.
        path: String,
        /// What the TOML parser said.
        reason: String,
    },
    /// More steps than [`MAX_SCRIPT_STEPS`].
    #[error("{path} has {count} steps; scripts with over {max} are refused")]
    TooManySteps {
        /// The script file.
        path: String,
        /// How many steps it has.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A `type` step's text over the command limit.
    #[error("{path}: step {step} (type): {too_long}")]
    CommandTooLong {
        /// The script file.
        path: String,
        /// The step's number, from 1.
        step: usize,
        /// The length and the limit.
        too_long: CommandTooLong,
    },
    /// A `draw` or `guide` step with more than [`MAX_STEP_POINTS`] points.
    #[error("{path}: step {step} ({name}) has {count} points; steps with over {max} are refused")]
    TooManyPoints {
        /// The script file.
        path: String,
        /// The step's number, from 1.
        step: usize,
        /// The step's name.
        name: &'static str,
        /// How many points it gives.
        count: usize,
        /// The limit.
        max: usize,
    },
    /// A coordinate or weight that is not finite or beyond its limit.
    #[error("{path}: step {step} ({name}) sets {field} to {}; it must be a number within ±{limit}", readable_number(.value))]
    BadNumber {
        /// The script file.
        path: String,
        /// The step's number, from 1.
        step: usize,
        /// The step's name.
        name: &'static str,
        /// The field (`left`, `points[3][0]`).
        field: String,
        /// The value given.
        value: f64,
        /// The largest magnitude allowed.
        limit: f64,
    },
    /// A step of another interface than the script's.
    #[error("{path}: step {step} ({name}) belongs to the {needs} interface, but the script tests {interface}")]
    WrongInterface {
        /// The script file.
        path: String,
        /// The step's number, from 1.
        step: usize,
        /// The step's name.
        name: &'static str,
        /// The interface the step needs.
        needs: Interface,
        /// The script's interface.
        interface: Interface,
    },
}

/// A step whose expectation was not met.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("step {step} ({name}): expected {expected}, but {seen}")]
pub struct StepFailed {
    /// The step's number, from 1.
    pub step: usize,
    /// The step's name (`expect_target`, …).
    pub name: &'static str,
    /// What the step expected.
    pub expected: String,
    /// What happened instead.
    pub seen: String,
}

impl Script {
    /// Reads the script at `path` (a regular file of at most [`MAX_SCRIPT_BYTES`]) and checks its
    /// steps against its interface and the bounds.
    pub fn load(path: &Path) -> Result<Script, ScriptError> {
        let shown = path.display().to_string();
        let text = read_text(path, MAX_SCRIPT_BYTES)
            .map_err(|error| ScriptError::Read { path: shown.clone(), reason: error.to_string() })?;
        let script: Script = toml::from_str(&text)
            .map_err(|error| ScriptError::Parse { path: shown.clone(), reason: error.to_string() })?;
        if script.steps.len() > MAX_SCRIPT_STEPS {
            return Err(ScriptError::TooManySteps { path: shown, count: script.steps.len(), max: MAX_SCRIPT_STEPS });
        }
        for (index, step) in script.steps.iter().enumerate() {
            if let Some(needs) = step.interface().filter(|needs| *needs != script.interface) {
                return Err(ScriptError::WrongInterface {
                    path: shown,
                    step: index + 1,
                    name: step.name(),
                    needs,
                    interface: script.interface,
                });
            }
            step.check_bounds().map_err(|bound| bound.at(&shown, index + 1, step.name()))?;
        }
        Ok(script)
    }
}

/// What a step exceeds, before the script and step are named.
enum StepBound {
    Command(CommandTooLong),
    Points(usize),
    Number { field: String, value: f64, limit: f64 },
}

impl StepBound {
    fn at(self, path: &str, step: usize, name: &'static str) -> ScriptError {
        let path = path.to_string();
        match self {
            StepBound::Command(too_long) => ScriptError::CommandTooLong { path, step, too_long },
            StepBound::Points(count) => ScriptError::TooManyPoints { path, step, name, count, max: MAX_STEP_POINTS },
            StepBound::Number { field, value, limit } => {
                ScriptError::BadNumber { path, step, name, field, value, limit }
            }
        }
    }
}

impl Step {
    /// The step's text, point count, coordinates and weights within their bounds.
    fn check_bounds(&self) -> Result<(), StepBound> {
        match self {
            Step::Type { text } | Step::DidYouSay { text: Some(text), .. } => {
                check_command(text).map_err(StepBound::Command)
            }
            Step::SetWeights { distance, left, right, front, back, .. } => {
                let weights =
                    [("distance", distance), ("left", left), ("right", right), ("front", front), ("back", back)];
                weights.into_iter().try_for_each(|(field, value)| check_number(|| field.into(), *value, WEIGHT_LIMIT))
            }
            Step::Draw { points } => check_points(points.iter().map(|p| p.as_slice()), points.len()),
            Step::Guide { points } => check_points(points.iter().map(|p| p.as_slice()), points.len()),
            _ => Ok(()),
        }
    }
}

fn check_points<'a>(points: impl Iterator<Item = &'a [f64]>, count: usize) -> Result<(), StepBound> {
    if count > MAX_STEP_POINTS {
        return Err(StepBound::Points(count));
    }
    for (index, point) in points.enumerate() {
        for (axis, value) in point.iter().enumerate() {
            check_number(|| format!("points[{index}][{axis}]"), *value, MAX_COORDINATE_M)?;
        }
    }
    Ok(())
}

fn check_number(field: impl FnOnce() -> String, value: f64, limit: f64) -> Result<(), StepBound> {
    if value.is_finite() && value.abs() <= limit {
        Ok(())
    } else {
        Err(StepBound::Number { field: field(), value, limit })
    }
}

/// What a finished script produced.
#[derive(Debug, Clone)]
pub struct ScriptReport {
    /// The session log.
    pub log: PathBuf,
    /// The Rerun recording.
    pub recording: PathBuf,
}

#[cfg(test)]
mod tests {
    use super::*;

    const BARTENDER_NL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../recordings/scripts/bartender_nl.toml");

    #[test]
    fn the_committed_bartender_script_parses_and_names_files_that_exist() {
        let script = Script::load(Path::new(BARTENDER_NL)).unwrap();
        assert_eq!((script.participant.as_str(), script.interface), ("P01", Interface::Nl));
        let marks = script.steps.iter().filter(|step| matches!(step, Step::Mark { .. })).count();
        assert_eq!(marks, 3);
        let base = Path::new(BARTENDER_NL).parent().unwrap();
        assert!(base.join(script.scene.as_ref().unwrap()).is_file());
        for step in &script.steps {
            if let Step::Speak { file, .. } = step {
                assert!(base.join(file).is_file(), "{} is missing", file.display());
            }
        }
    }

    #[test]
    fn every_step_kind_parses_from_its_documented_form() {
        let text = r#"
            participant = "P09"
            interface = "nl"
            [[step]]
            do = "type"
            text = "closer to the bottle"
            [[step]]
            do = "speak"
            file = "a.wav"
            [[step]]
            do = "expect_target"
            object = "wine bottle"
            [[step]]
            do = "expect_safety"
            result = "violation"
            [[step]]
            do = "confirm"
            [[step]]
            do = "reject"
            [[step]]
            do = "undo"
            [[step]]
            do = "redo"
            [[step]]
            do = "wait_outcome"
            [[step]]
            do = "mark"
            result = "failure"
            [[step]]
            do = "rate"
            answers = { satisfied = 4, easy = 5 }
        "#;
        let script: Script = toml::from_str(text).unwrap();
        let names: Vec<&str> = script.steps.iter().map(Step::name).collect();
        assert_eq!(
            names,
            [
                "type",
                "speak",
                "expect_target",
                "expect_safety",
                "confirm",
                "reject",
                "undo",
                "redo",
                "wait_outcome",
                "mark",
                "rate"
            ]
        );
        let Step::Rate { answers } = &script.steps[10] else { unreachable!() };
        assert_eq!(answers.get("easy"), Some(&5));
        assert_eq!(script.steps[8], Step::WaitOutcome { expect: OutcomeExpectation::Succeeded });
        assert_eq!(script.first_trial, 1);
    }

    #[test]
    fn the_other_interfaces_steps_parse_from_their_documented_form() {
        let text = r#"
            participant = "P09"
            interface = "prog"
            [[step]]
            do = "set_weights"
            target = "crystal glasses"
            distance = 1.5
            back = 0.5
            [[step]]
            do = "draw"
            points = [[0.42, -0.42], [0.33, 0.0], [0.55, 0.42]]
            [[step]]
            do = "guide"
            points = [[0.42, -0.42, 0.20], [0.55, 0.42, 0.20]]
        "#;
        let script: Script = toml::from_str(text).unwrap();
        assert_eq!(
            script.steps[0],
            Step::SetWeights {
                target: Some("crystal glasses".into()),
                distance: 1.5,
                left: 0.0,
                right: 0.0,
                front: 0.0,
                back: 0.5
            }
        );
        assert_eq!(script.steps[1], Step::Draw { points: vec![[0.42, -0.42], [0.33, 0.0], [0.55, 0.42]] });
        assert_eq!(script.steps[2].interface(), Some(Interface::Kinesthetic));
    }

    #[test]
    fn a_step_of_another_interface_is_refused_naming_both() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("mixed.toml");
        let text = "participant = \"P1\"\ninterface = \"draw\"\n[[step]]\ndo = \"type\"\ntext = \"closer\"\n";
        std::fs::write(&path, text).unwrap();
        let error = Script::load(&path).unwrap_err().to_string();
        assert!(error.ends_with("step 1 (type) belongs to the nl interface, but the script tests draw"), "{error}");
    }

    #[test]
    fn the_committed_scripts_of_the_other_interfaces_parse_with_three_trials_each() {
        for (file, interface) in [
            ("bartender_prog.toml", Interface::Prog),
            ("bartender_draw.toml", Interface::Draw),
            ("bartender_kinesthetic.toml", Interface::Kinesthetic),
        ] {
            let path = Path::new(BARTENDER_NL).with_file_name(file);
            let script = Script::load(&path).unwrap();
            assert_eq!(script.interface, interface, "{file}");
            let marks = script.steps.iter().filter(|step| matches!(step, Step::Mark { .. })).count();
            assert_eq!(marks, 3, "{file}");
        }
    }

    #[test]
    fn a_misspelt_step_is_refused_with_the_file_name() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("typo.toml");
        std::fs::write(&path, "participant = \"P1\"\ninterface = \"nl\"\n[[step]]\ndo = \"confrim\"\n").unwrap();
        let error = Script::load(&path).unwrap_err().to_string();
        assert!(error.contains("typo.toml is not a valid script") && error.contains("confrim"), "{error}");
    }

    #[test]
    fn a_failed_step_names_its_number_the_expectation_and_what_was_seen() {
        let failed = StepFailed {
            step: 4,
            name: "expect_target",
            expected: "target 'cellphone'".into(),
            seen: "the proposal is about 'wine bottle' (similarity 0.81)".into(),
        };
        assert_eq!(
            failed.to_string(),
            "step 4 (expect_target): expected target 'cellphone', but the proposal is about 'wine bottle' (similarity 0.81)"
        );
    }

    fn load_error(text: &str) -> String {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("bounds.toml");
        std::fs::write(&path, text).unwrap();
        Script::load(&path).unwrap_err().to_string()
    }

    #[test]
    fn a_script_over_its_bounds_is_refused_naming_the_step_and_the_value() {
        let nl = "participant = \"P1\"\ninterface = \"nl\"\n";
        let long = format!("{nl}[[step]]\ndo = \"type\"\ntext = \"{}\"\n", "a".repeat(1_001));
        assert!(
            load_error(&long).ends_with(
                "step 1 (type): the command is 1001 characters long; commands over 1000 characters are refused"
            ),
            "{}",
            load_error(&long)
        );
        let steps = format!("{nl}{}", "[[step]]\ndo = \"confirm\"\n".repeat(MAX_SCRIPT_STEPS + 1));
        assert!(load_error(&steps).ends_with("has 1001 steps; scripts with over 1000 are refused"));
        let prog = "participant = \"P1\"\ninterface = \"prog\"\n[[step]]\ndo = \"set_weights\"\nleft = 1e308\n";
        assert!(load_error(prog).ends_with("step 1 (set_weights) sets left to 1e308; it must be a number within ±3"));
        let points: Vec<String> = (0..=MAX_STEP_POINTS).map(|_| "[0.5, 0.1]".to_string()).collect();
        let draw = format!(
            "participant = \"P1\"\ninterface = \"draw\"\n[[step]]\ndo = \"draw\"\npoints = [{}]\n",
            points.join(", ")
        );
        assert!(load_error(&draw).ends_with("step 1 (draw) has 501 points; steps with over 500 are refused"));
        let nan = "participant = \"P1\"\ninterface = \"draw\"\n[[step]]\ndo = \"draw\"\npoints = [[0.5, nan]]\n";
        assert!(load_error(nan).ends_with("sets points[0][1] to NaN; it must be a number within ±5"));
    }

    #[test]
    fn a_device_is_refused_as_a_script() {
        let error = Script::load(Path::new("/dev/zero")).unwrap_err().to_string();
        assert_eq!(error, "cannot read the script /dev/zero: it is a character device, not a regular file");
    }
}
