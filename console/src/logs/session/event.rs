//! The records of a session log: one [`Record`] per line, a common header plus one [`Event`].

use std::fmt;
use std::str::FromStr;

use reshaper::model::StageTimings;
use serde::{Deserialize, Serialize};

/// A waypoint as logged: `[x, y, z]`, metres, world frame (`panda_link0`).
pub type Waypoint = [f64; 3];

/// The interface a study session tests, as in the paper's user study.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Interface {
    /// Natural-language commands, typed or spoken.
    Nl,
    /// Kinesthetic teaching: the arm is guided by hand.
    Kinesthetic,
    /// The path is drawn on the plot.
    Draw,
    /// Programming the optimiser's cost weights with the keyboard.
    Prog,
}

impl Interface {
    /// Every interface, in the paper's table order.
    pub const ALL: [Interface; 4] = [Interface::Nl, Interface::Kinesthetic, Interface::Draw, Interface::Prog];

    /// The identifier used on the command line and in logs (`nl`, `kinesthetic`, `draw`, `prog`).
    pub fn id(self) -> &'static str {
        match self {
            Interface::Nl => "nl",
            Interface::Kinesthetic => "kinesthetic",
            Interface::Draw => "draw",
            Interface::Prog => "prog",
        }
    }

    /// The name used in the paper's table ("NL", "Kinesthetic", "Draw", "Prog").
    pub fn display_name(self) -> &'static str {
        match self {
            Interface::Nl => "NL",
            Interface::Kinesthetic => "Kinesthetic",
            Interface::Draw => "Draw",
            Interface::Prog => "Prog",
        }
    }
}

impl fmt::Display for Interface {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.id())
    }
}

/// An interface name that is not one of `nl`, `kinesthetic`, `draw`, `prog`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("unknown interface '{name}'; expected one of nl, kinesthetic, draw, prog")]
pub struct UnknownInterface {
    /// The name given.
    pub name: String,
}

impl FromStr for Interface {
    type Err = UnknownInterface;

    fn from_str(name: &str) -> Result<Interface, UnknownInterface> {
        Interface::ALL
            .into_iter()
            .find(|interface| interface.id() == name)
            .ok_or_else(|| UnknownInterface { name: name.to_owned() })
    }
}

/// One line of a session log.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Record {
    /// Milliseconds since the session started, from a monotonic clock.
    pub t_ms: u64,
    /// Wall-clock time, RFC 3339 in UTC with milliseconds (`2026-05-04T09:30:00.123Z`).
    pub wall: String,
    /// The participant's id.
    pub participant: String,
    /// The interface under test.
    pub interface: Interface,
    /// The trial the event belongs to.
    pub trial: u32,
    /// What happened.
    #[serde(flatten)]
    pub event: Event,
}

/// What happened, tagged by `"event"` in the JSON line.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "event", rename_all = "snake_case")]
pub enum Event {
    /// The first record of every log.
    SessionStart {
        /// The scene's name ("bartender").
        scene: String,
        /// The `sayshape` version that wrote the log.
        tool_version: String,
        /// This session's id, unique to the session and kept by any copy of its log (so a study
        /// export counts a log given twice once); absent in logs written before it existed.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        session_id: Option<String>,
    },
    /// A trial began; its number is the record's `trial`.
    TrialStart,
    /// The operator gave a command.
    Command {
        /// Typed text or a recorded audio file.
        input: CommandInput,
    },
    /// Speech recognition turned a spoken command into text.
    Transcript {
        /// The recogniser's raw text.
        heard: String,
        /// The command after object-name corrections.
        corrected: String,
        /// Object names that were corrected.
        corrections: Vec<NameCorrection>,
    },
    /// A reshaped path was offered to the operator.
    Proposal {
        /// The proposal's number within the trial, from 1.
        iteration: u32,
        /// The command the proposal answers (for Draw, Kinesthetic and Prog: what the operator did).
        command: String,
        /// The path the command was applied to.
        original: Vec<Waypoint>,
        /// The proposed path.
        reshaped: Vec<Waypoint>,
        /// The proposed path's speed factor at each waypoint (1.0 = the robot's default speed);
        /// absent when every factor is 1.0.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        speed: Vec<f64>,
        /// The original path's speed factor at each waypoint (an earlier command's); absent when
        /// every factor is 1.0.
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        original_speed: Vec<f64>,
        /// The scene object the proposal is about; absent for drawn and guided paths.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        target: Option<String>,
        /// The command's similarity to `target` (1 = identical); NL only.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        similarity: Option<f64>,
        /// Reshape latency per stage.
        #[serde(with = "timing_fields")]
        timing: StageTimings,
        /// Set when the command named an object the scene does not have (the sentence saying so).
        #[serde(default, skip_serializing_if = "Option::is_none")]
        unknown_target: Option<String>,
        /// What else the operator was told (the refinement, the margin's limit on the effect).
        #[serde(default, skip_serializing_if = "Vec::is_empty")]
        notes: Vec<String>,
    },
    /// The safety envelope's verdict on the latest proposal.
    Safety {
        /// Whether the path may be sent (no violation).
        ok: bool,
        /// One sentence per violation.
        violations: Vec<String>,
    },
    /// The operator accepted proposal `iteration`; it becomes the new original.
    Confirm {
        /// The proposal's number within the trial.
        iteration: u32,
    },
    /// The operator rejected proposal `iteration`.
    Reject {
        /// The proposal's number within the trial.
        iteration: u32,
    },
    /// Proposal `iteration` named an object the scene does not have; the operator said the
    /// command is about `object`, and it is reshaped again.
    TargetPicked {
        /// The proposal's number within the trial.
        iteration: u32,
        /// The scene label picked.
        object: String,
    },
    /// The operator went back to the previous accepted path.
    Undo,
    /// The operator went forward again to the path that was undone.
    Redo,
    /// A confirmed path was sent to the robot.
    Send {
        /// The proposal that was sent.
        iteration: u32,
        /// The number of waypoints sent.
        waypoints: usize,
    },
    /// An execution ended.
    Outcome {
        /// How it ended.
        result: ExecutionResult,
        /// The tool positions the robot reported during the execution (may be empty).
        executed: Vec<Waypoint>,
    },
    /// The coordinator marked the trial a success or a failure.
    TrialMarked {
        /// The mark.
        result: TrialMark,
    },
    /// The participant answered the questionnaire: after a block (the session's interface) or
    /// after the trial the record names. Logs written before questionnaires existed have none.
    Ratings {
        /// What was rated: the block or the record's trial.
        scope: RatingScope,
        /// The lowest answer of the scale.
        scale_min: u8,
        /// The highest answer of the scale.
        scale_max: u8,
        /// One answer per questionnaire item, in the questionnaire's order.
        answers: Vec<RatingAnswer>,
    },
    /// The last record of a log closed normally.
    SessionEnd,
}

impl Event {
    /// The `"event"` tag this event is written with.
    pub fn tag(&self) -> &'static str {
        match self {
            Event::SessionStart { .. } => "session_start",
            Event::TrialStart => "trial_start",
            Event::Command { .. } => "command",
            Event::Transcript { .. } => "transcript",
            Event::Proposal { .. } => "proposal",
            Event::Safety { .. } => "safety",
            Event::Confirm { .. } => "confirm",
            Event::Reject { .. } => "reject",
            Event::TargetPicked { .. } => "target_picked",
            Event::Undo => "undo",
            Event::Redo => "redo",
            Event::Send { .. } => "send",
            Event::Outcome { .. } => "outcome",
            Event::TrialMarked { .. } => "trial_marked",
            Event::Ratings { .. } => "ratings",
            Event::SessionEnd => "session_end",
        }
    }
}

/// How a command was given.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum CommandInput {
    /// Typed on the command line.
    Typed {
        /// The text.
        text: String,
    },
    /// Spoken; the text follows in a `transcript` record.
    Audio {
        /// The recorded or replayed WAV file.
        file: String,
    },
}

/// An object name the recogniser mapped onto a scene label.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct NameCorrection {
    /// What was heard ("wind glass").
    pub heard: String,
    /// The scene label it became ("wine glass").
    pub corrected: String,
}

/// The log's form of [`StageTimings`]: the same milliseconds, named `encode_ms`, `decode_ms`,
/// `refine_ms` (of which `follow_ms` and `resample_ms`) and `total_ms` in the JSON line (the
/// three are absent from logs written before they were measured and read as 0).
mod timing_fields {
    use reshaper::model::StageTimings;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    #[derive(Serialize, Deserialize)]
    struct Fields {
        encode_ms: f64,
        decode_ms: f64,
        #[serde(default)]
        refine_ms: f64,
        #[serde(default)]
        follow_ms: f64,
        #[serde(default)]
        resample_ms: f64,
        total_ms: f64,
    }

    pub fn serialize<S: Serializer>(timing: &StageTimings, serializer: S) -> Result<S::Ok, S::Error> {
        Fields {
            encode_ms: timing.encode,
            decode_ms: timing.decode,
            refine_ms: timing.refine,
            follow_ms: timing.follow,
            resample_ms: timing.resample,
            total_ms: timing.total,
        }
        .serialize(serializer)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(deserializer: D) -> Result<StageTimings, D::Error> {
        let fields = Fields::deserialize(deserializer)?;
        Ok(StageTimings {
            encode: fields.encode_ms,
            decode: fields.decode_ms,
            refine: fields.refine_ms,
            follow: fields.follow_ms,
            resample: fields.resample_ms,
            total: fields.total_ms,
        })
    }
}

/// How an execution on the robot ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "snake_case")]
pub enum ExecutionResult {
    /// The robot reached the goal.
    Succeeded {
        /// How long the execution took, milliseconds.
        duration_ms: u64,
    },
    /// The robot or the link failed.
    Failed {
        /// What went wrong.
        reason: String,
    },
    /// The operator cancelled and the robot stopped.
    Cancelled,
    /// The last safety check before sending refused the path.
    Refused {
        /// Every violation found.
        violations: Vec<String>,
    },
}

/// What a questionnaire's answers are about.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum RatingScope {
    /// The whole block: every trial of the session's interface.
    Block,
    /// The one trial the record names.
    Trial,
}

/// One questionnaire answer.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct RatingAnswer {
    /// The item's id ("satisfied").
    pub item: String,
    /// The answer, on the questionnaire's scale.
    pub value: u8,
}

/// The coordinator's mark on a trial.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TrialMark {
    /// The participant reached the task's goal.
    Success,
    /// The participant gave up or the trial was stopped.
    Failure,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn record(event: Event) -> Record {
        Record {
            t_ms: 1500,
            wall: "2026-05-04T09:30:00.123Z".into(),
            participant: "P01".into(),
            interface: Interface::Draw,
            trial: 2,
            event,
        }
    }

    #[test]
    fn a_record_is_one_flat_json_object_tagged_by_event() {
        let line = serde_json::to_string(&record(Event::Confirm { iteration: 3 })).unwrap();
        assert_eq!(
            line,
            r#"{"t_ms":1500,"wall":"2026-05-04T09:30:00.123Z","participant":"P01","interface":"draw","trial":2,"event":"confirm","iteration":3}"#
        );
    }

    #[test]
    fn every_event_kind_survives_a_json_round_trip() {
        let events = vec![
            Event::SessionStart { scene: "bartender".into(), tool_version: "0.1.0".into(), session_id: None },
            Event::TrialStart,
            Event::Command { input: CommandInput::Typed { text: "go left of the bottle".into() } },
            Event::Command { input: CommandInput::Audio { file: "recordings/left.wav".into() } },
            Event::Transcript {
                heard: "avoid the wind glass".into(),
                corrected: "avoid the wine glass".into(),
                corrections: vec![NameCorrection { heard: "wind glass".into(), corrected: "wine glass".into() }],
            },
            Event::Proposal {
                iteration: 1,
                command: "stay further from the glasses".into(),
                original: vec![[0.3, -0.2, 0.2], [0.5, 0.2, 0.25]],
                reshaped: vec![[0.3, -0.2, 0.2], [0.45, 0.0, 0.22], [0.5, 0.2, 0.25]],
                speed: Vec::new(),
                original_speed: Vec::new(),
                target: Some("crystal glasses".into()),
                similarity: Some(0.875),
                timing: StageTimings {
                    encode: 12.5,
                    decode: 30.0,
                    refine: 0.0,
                    follow: 0.0,
                    resample: 0.0,
                    total: 44.25,
                },
                unknown_target: None,
                notes: Vec::new(),
            },
            Event::Proposal {
                iteration: 2,
                command: "drawn path (14 points)".into(),
                original: vec![[0.3, -0.2, 0.2], [0.5, 0.2, 0.25]],
                reshaped: vec![[0.3, -0.2, 0.2], [0.5, 0.2, 0.25]],
                speed: Vec::new(),
                original_speed: Vec::new(),
                target: None,
                similarity: None,
                timing: StageTimings { encode: 0.0, decode: 0.0, refine: 0.0, follow: 0.0, resample: 0.0, total: 3.5 },
                unknown_target: None,
                notes: Vec::new(),
            },
            Event::Safety { ok: false, violations: vec!["waypoint 4 is 0.010 m from 'crystal glasses'".into()] },
            Event::Reject { iteration: 1 },
            Event::Undo,
            Event::Redo,
            Event::Send { iteration: 2, waypoints: 40 },
            Event::Outcome {
                result: ExecutionResult::Succeeded { duration_ms: 4200 },
                executed: vec![[0.3, -0.2, 0.2]],
            },
            Event::Outcome { result: ExecutionResult::Failed { reason: "goal rejected".into() }, executed: vec![] },
            Event::Outcome { result: ExecutionResult::Cancelled, executed: vec![] },
            Event::Outcome {
                result: ExecutionResult::Refused { violations: vec!["too fast".into()] },
                executed: vec![],
            },
            Event::TrialMarked { result: TrialMark::Failure },
            Event::Ratings {
                scope: RatingScope::Block,
                scale_min: 1,
                scale_max: 5,
                answers: vec![RatingAnswer { item: "satisfied".into(), value: 4 }],
            },
            Event::SessionEnd,
        ];
        for event in events {
            let original = record(event);
            let line = serde_json::to_string(&original).unwrap();
            let parsed: Record = serde_json::from_str(&line).unwrap();
            assert_eq!(parsed, original, "{line}");
            assert!(line.contains(&format!(r#""event":"{}""#, original.event.tag())), "{line}");
        }
    }

    #[test]
    fn interfaces_parse_from_their_ids_and_reject_other_names() {
        for interface in Interface::ALL {
            assert_eq!(interface.id().parse::<Interface>(), Ok(interface));
        }
        let error = "language".parse::<Interface>().unwrap_err();
        assert!(error.to_string().contains("'language'"), "{error}");
    }
}
