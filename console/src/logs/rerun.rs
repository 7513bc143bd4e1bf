//! The Rerun recording of a session: one `.rrd` file, optionally streamed live to a viewer.
//!
//! [`Recorder::create`] logs the scene and the scene's path; [`Recorder::record`] then takes every
//! [`Record`] the session log wrote, so the recording and the log always tell the same story.
//!
//! Timelines:
//! - `session_time`: the record's `t_ms`, as a duration since the session started;
//! - `iteration`: 0 for the scene's path, then 1, 2, … for every proposal of the session (counted
//!   across trials, so that no two proposals share a time); later records keep the latest value;
//! - `trial`: the record's trial number.
//!
//! Entity paths (world frame `panda_link0`, metres, z up):
//! - `world` — view coordinates, right-handed z up (static);
//! - `world/table` — the table outline as a line strip at z = 0 (static);
//! - `world/objects` — the objects as labelled points at their centre, half their height up, with
//!   the disc radius as point radius (static);
//! - `world/objects/footprints` — each object's disc as a labelled circle at z = 0 (static);
//! - `world/paths/original` — the path a proposal was applied to (the scene's path at iteration 0);
//! - `world/paths/proposal` — the proposed path, labelled with its command;
//! - `world/paths/proposal/speed` — the proposed path's waypoints coloured by their speed factor:
//!   the proposal's colour at the default speed, bluer where slower, redder where faster;
//! - `world/paths/executed` — the tool positions the robot reported during an execution;
//! - `log/commands`, `log/transcripts`, `log/safety`, `log/operator` (confirm, reject, undo, redo,
//!   send), `log/robot` (outcomes), `log/study` (session and trial start, marks, end) — text logs;
//! - `latency/reshape/encode_ms`, `latency/reshape/decode_ms`, `latency/reshape/total_ms`,
//!   `latency/execution_s` — scalars;
//! - `speed/proposal` — the proposed path's speed factor at each waypoint (1.0 = the robot's
//!   default speed), a bar chart over the waypoints' indices;
//! - `speed/original` — the same for the path the proposal was applied to.

use std::path::{Path, PathBuf};
use std::time::Duration;

use rerun::external::re_uri::ProxyUri;
use rerun::sink::{FileSink, GrpcSink, LogSink};
use rerun::{
    BarChart, Color, LineStrips3D, Points3D, RecordingStream, RecordingStreamBuilder, Scalars, TextLog, TextLogLevel,
    ViewCoordinates,
};
use reshaper::{Scene, Trajectory};

use crate::logs::session::{CommandInput, Event, ExecutionResult, Record, TrialMark, Waypoint};

/// Entity path of the scene's table outline.
pub const TABLE_ENTITY: &str = "world/table";
/// Entity path of the scene's objects.
pub const OBJECTS_ENTITY: &str = "world/objects";
/// Entity path of the objects' disc outlines.
pub const FOOTPRINTS_ENTITY: &str = "world/objects/footprints";
/// Entity path of the path each proposal was applied to.
pub const ORIGINAL_ENTITY: &str = "world/paths/original";
/// Entity path of the proposed paths.
pub const PROPOSAL_ENTITY: &str = "world/paths/proposal";
/// Entity path of the proposed paths' waypoints, coloured by their speed factor.
pub const PROPOSAL_SPEED_POINTS_ENTITY: &str = "world/paths/proposal/speed";
/// Entity path of the proposed paths' speed factors, one bar per waypoint.
pub const PROPOSAL_SPEED_ENTITY: &str = "speed/proposal";
/// Entity path of the original paths' speed factors, one bar per waypoint.
pub const ORIGINAL_SPEED_ENTITY: &str = "speed/original";
/// Entity path of the executed paths.
pub const EXECUTED_ENTITY: &str = "world/paths/executed";
/// Entity path of the commands' text log.
pub const COMMANDS_ENTITY: &str = "log/commands";
/// Entity path of the transcripts' text log.
pub const TRANSCRIPTS_ENTITY: &str = "log/transcripts";
/// Entity path of the safety verdicts' text log.
pub const SAFETY_ENTITY: &str = "log/safety";
/// Entity path of the operator's decisions' text log.
pub const OPERATOR_ENTITY: &str = "log/operator";
/// Entity path of the robot outcomes' text log.
pub const ROBOT_ENTITY: &str = "log/robot";
/// Entity path of the study events' text log.
pub const STUDY_ENTITY: &str = "log/study";
/// Entity path of the text-encoding latency, milliseconds.
pub const ENCODE_LATENCY_ENTITY: &str = "latency/reshape/encode_ms";
/// Entity path of the decoding latency, milliseconds.
pub const DECODE_LATENCY_ENTITY: &str = "latency/reshape/decode_ms";
/// Entity path of the whole reshape's latency, milliseconds.
pub const TOTAL_LATENCY_ENTITY: &str = "latency/reshape/total_ms";
/// Entity path of the duration of succeeded executions, seconds.
pub const EXECUTION_DURATION_ENTITY: &str = "latency/execution_s";

const ORIGINAL_COLOR: [u8; 3] = [160, 160, 160];
const PROPOSAL_COLOR: [u8; 3] = [255, 140, 0];
const EXECUTED_COLOR: [u8; 3] = [40, 180, 80];
const SCENE_COLOR: [u8; 3] = [90, 130, 200];
/// The colour of a waypoint at half the default speed or slower.
const SLOW_COLOR: [u8; 3] = [40, 110, 255];
/// The colour of a waypoint at one and a half times the default speed or faster.
const FAST_COLOR: [u8; 3] = [230, 30, 30];
/// How far a speed factor is from the default when its waypoint takes the slow or fast colour.
const FULL_SPEED_CHANGE: f64 = 0.5;
/// The radius of the speed-coloured waypoints.
const SPEED_POINT_RADIUS: f32 = 0.008;
const PATH_RADIUS: f32 = 0.004;
const CIRCLE_SEGMENTS: usize = 48;
const FLUSH_TIMEOUT: Duration = Duration::from_secs(10);

/// Whether, and where, to stream the recording live besides writing the `.rrd` file.
#[derive(Debug, Clone, PartialEq, Eq, Default)]
pub enum LiveViewer {
    /// Only write the file.
    #[default]
    Off,
    /// Start a `rerun` viewer from `PATH` (or reuse one on the default port) and stream to it.
    Spawn,
    /// Stream to a running viewer: `HOST:PORT`, or a full `rerun+http://HOST:PORT/proxy` URL.
    Connect(String),
}

/// What went wrong recording.
#[derive(Debug, thiserror::Error)]
pub enum RecordingError {
    /// The `.rrd` file could not be created.
    #[error("cannot create Rerun recording {path}: {reason}")]
    Create {
        /// The file.
        path: String,
        /// Why.
        reason: String,
    },
    /// The viewer address is not a Rerun gRPC proxy address.
    #[error("'{address}' is not a Rerun viewer address (HOST:PORT or rerun+http://HOST:PORT/proxy): {reason}")]
    Address {
        /// The address given.
        address: String,
        /// What the URL parser said.
        reason: String,
    },
    /// No viewer could be started.
    #[error("cannot start the Rerun viewer (install it with `pip install rerun-sdk==0.36.3`): {0}")]
    Spawn(String),
    /// Data could not be logged to an entity.
    #[error("cannot log {entity} to the Rerun recording: {reason}")]
    Log {
        /// The entity path.
        entity: &'static str,
        /// Rerun's reason.
        reason: String,
    },
    /// The recording could not be flushed when the session ended.
    #[error("cannot finish the Rerun recording {path}: {reason}")]
    Flush {
        /// The file.
        path: String,
        /// Rerun's reason.
        reason: String,
    },
}

/// A session's Rerun recording.
pub struct Recorder {
    stream: RecordingStream,
    path: PathBuf,
    iteration: i64,
}

impl Recorder {
    /// Creates the `.rrd` file at `path` (and the live stream, if asked), and logs `scene` and the
    /// path every trial starts from at iteration 0.
    pub fn create(
        path: &Path,
        scene: &Scene,
        scene_path: &Trajectory,
        live: &LiveViewer,
    ) -> Result<Recorder, RecordingError> {
        let create_error = |reason: String| RecordingError::Create { path: path.display().to_string(), reason };
        let file = FileSink::new(path).map_err(|error| create_error(error.to_string()))?;
        let mut sinks: Vec<Box<dyn LogSink>> = vec![Box::new(file)];
        if let Some(grpc) = live_sink(live)? {
            sinks.push(Box::new(grpc));
        }
        let name = path.file_stem().map(|stem| stem.to_string_lossy().into_owned()).unwrap_or_default();
        let stream = RecordingStreamBuilder::new("sayshape")
            .recording_name(name)
            .set_sinks(sinks)
            .map_err(|error| create_error(error.to_string()))?;
        let recorder = Recorder { stream, path: path.to_owned(), iteration: 0 };
        recorder.log_scene(scene)?;
        recorder.stream.set_duration_secs("session_time", 0.0);
        recorder.stream.set_time_sequence("iteration", 0);
        recorder.log(ORIGINAL_ENTITY, &path_strip(scene_path.waypoints(), "scene path", ORIGINAL_COLOR))?;
        Ok(recorder)
    }

    /// Logs one session-log record (see the module docs for what goes where).
    pub fn record(&mut self, record: &Record) -> Result<(), RecordingError> {
        self.stream.set_duration_secs("session_time", record.t_ms as f64 / 1000.0);
        self.stream.set_time_sequence("trial", i64::from(record.trial));
        match &record.event {
            Event::SessionStart { scene, tool_version, .. } => self.text(
                STUDY_ENTITY,
                TextLogLevel::INFO,
                format!(
                    "session of {} on {} (scene '{scene}', sayshape {tool_version})",
                    record.participant, record.interface
                ),
            ),
            Event::TrialStart => self.text(STUDY_ENTITY, TextLogLevel::INFO, format!("trial {} started", record.trial)),
            Event::Command { input: CommandInput::Typed { text } } => {
                self.text(COMMANDS_ENTITY, TextLogLevel::INFO, format!("typed: {text}"))
            }
            Event::Command { input: CommandInput::Audio { file } } => {
                self.text(COMMANDS_ENTITY, TextLogLevel::INFO, format!("spoken: {file}"))
            }
            Event::Transcript { heard, corrected, corrections } => {
                let mut text = format!("heard '{heard}'");
                if !corrections.is_empty() {
                    let fixes: Vec<String> =
                        corrections.iter().map(|fix| format!("'{}' → '{}'", fix.heard, fix.corrected)).collect();
                    text.push_str(&format!(", corrected {} to '{corrected}'", fixes.join(", ")));
                }
                self.text(TRANSCRIPTS_ENTITY, TextLogLevel::INFO, text)
            }
            Event::Proposal { .. } => self.record_proposal(&record.event),
            Event::Safety { ok: true, .. } => self.text(SAFETY_ENTITY, TextLogLevel::INFO, "safe".to_owned()),
            Event::Safety { ok: false, violations } => {
                self.text(SAFETY_ENTITY, TextLogLevel::WARN, format!("unsafe: {}", violations.join("; ")))
            }
            Event::Confirm { iteration } => {
                self.text(OPERATOR_ENTITY, TextLogLevel::INFO, format!("confirmed #{iteration}"))
            }
            Event::Reject { iteration } => {
                self.text(OPERATOR_ENTITY, TextLogLevel::INFO, format!("rejected #{iteration}"))
            }
            Event::TargetPicked { iteration, object } => {
                self.text(OPERATOR_ENTITY, TextLogLevel::INFO, format!("#{iteration} is about '{object}'"))
            }
            Event::Undo => self.text(OPERATOR_ENTITY, TextLogLevel::INFO, "undo".to_owned()),
            Event::Redo => self.text(OPERATOR_ENTITY, TextLogLevel::INFO, "redo".to_owned()),
            Event::Send { iteration, waypoints } => self.text(
                OPERATOR_ENTITY,
                TextLogLevel::INFO,
                format!("sent #{iteration} ({waypoints} waypoints) to the robot"),
            ),
            Event::Outcome { result, executed } => self.record_outcome(result, executed),
            Event::TrialMarked { result } => {
                let mark = match result {
                    TrialMark::Success => "a success",
                    TrialMark::Failure => "a failure",
                };
                self.text(STUDY_ENTITY, TextLogLevel::INFO, format!("trial {} marked {mark}", record.trial))
            }
            Event::Ratings { answers, scale_max, .. } => {
                let answers: Vec<String> =
                    answers.iter().map(|answer| format!("{} {}/{scale_max}", answer.item, answer.value)).collect();
                self.text(STUDY_ENTITY, TextLogLevel::INFO, format!("rated: {}", answers.join(", ")))
            }
            Event::SessionEnd => self.text(STUDY_ENTITY, TextLogLevel::INFO, "session ended".to_owned()),
        }
    }

    /// Logs a proposal: its original and reshaped paths on the proposal's iteration, its
    /// latencies, and what the operator was told about it.
    fn record_proposal(&mut self, event: &Event) -> Result<(), RecordingError> {
        let Event::Proposal {
            iteration,
            command,
            original,
            reshaped,
            speed,
            original_speed,
            target,
            similarity,
            timing,
            unknown_target,
            notes,
        } = event
        else {
            return Ok(());
        };
        self.iteration += 1;
        self.stream.set_time_sequence("iteration", self.iteration);
        self.log(ORIGINAL_ENTITY, &path_strip(original, "original", ORIGINAL_COLOR))?;
        let label = match (target, similarity) {
            (Some(target), Some(similarity)) => format!("#{iteration}: {command} → {target} ({similarity:.2})"),
            (Some(target), None) => format!("#{iteration}: {command} → {target}"),
            (None, _) => format!("#{iteration}: {command}"),
        };
        self.log(PROPOSAL_ENTITY, &path_strip(reshaped, &label, PROPOSAL_COLOR))?;
        self.record_speed(reshaped, speed)?;
        self.log(
            ORIGINAL_SPEED_ENTITY,
            &BarChart::new(factors_of(original, original_speed)).with_color(rgb(ORIGINAL_COLOR)),
        )?;
        self.log(ENCODE_LATENCY_ENTITY, &Scalars::single(timing.encode))?;
        self.log(DECODE_LATENCY_ENTITY, &Scalars::single(timing.decode))?;
        self.log(TOTAL_LATENCY_ENTITY, &Scalars::single(timing.total))?;
        for note in unknown_target.iter().chain(notes) {
            self.text(OPERATOR_ENTITY, TextLogLevel::INFO, format!("#{iteration}: {note}"))?;
        }
        Ok(())
    }

    /// Logs a proposed path's speed factors (`speed` empty: the default everywhere): its
    /// waypoints coloured by them, and one bar per waypoint. Logged for every proposal, so a
    /// proposal at the default speed replaces an earlier slowed one.
    fn record_speed(&self, reshaped: &[Waypoint], speed: &[f64]) -> Result<(), RecordingError> {
        let factors = factors_of(reshaped, speed);
        let points = Points3D::new(reshaped.iter().map(|p| [p[0] as f32, p[1] as f32, p[2] as f32]))
            .with_colors(factors.iter().map(|&factor| rgb(speed_color(factor))))
            .with_radii([SPEED_POINT_RADIUS]);
        self.log(PROPOSAL_SPEED_POINTS_ENTITY, &points)?;
        self.log(PROPOSAL_SPEED_ENTITY, &BarChart::new(factors).with_color(rgb(PROPOSAL_COLOR)))
    }

    /// Logs how an execution ended, with the path the robot reported.
    fn record_outcome(&mut self, result: &ExecutionResult, executed: &[Waypoint]) -> Result<(), RecordingError> {
        if !executed.is_empty() {
            self.log(EXECUTED_ENTITY, &path_strip(executed, "executed", EXECUTED_COLOR))?;
        }
        match result {
            ExecutionResult::Succeeded { duration_ms } => {
                self.log(EXECUTION_DURATION_ENTITY, &Scalars::single(*duration_ms as f64 / 1000.0))?;
                self.text(
                    ROBOT_ENTITY,
                    TextLogLevel::INFO,
                    format!("succeeded in {:.1} s", *duration_ms as f64 / 1000.0),
                )
            }
            ExecutionResult::Failed { reason } => {
                self.text(ROBOT_ENTITY, TextLogLevel::ERROR, format!("failed: {reason}"))
            }
            ExecutionResult::Cancelled => self.text(ROBOT_ENTITY, TextLogLevel::WARN, "cancelled".to_owned()),
            ExecutionResult::Refused { violations } => {
                self.text(ROBOT_ENTITY, TextLogLevel::WARN, format!("refused: {}", violations.join("; ")))
            }
        }
    }

    /// Flushes everything to the file (and the live viewer) and closes the recording.
    pub fn finish(self) -> Result<(), RecordingError> {
        self.stream
            .flush_with_timeout(FLUSH_TIMEOUT)
            .map_err(|error| RecordingError::Flush { path: self.path.display().to_string(), reason: error.to_string() })
    }

    fn log_scene(&self, scene: &Scene) -> Result<(), RecordingError> {
        self.log_static("world", &ViewCoordinates::RIGHT_HAND_Z_UP())?;
        let table = scene.table;
        let corners = [
            [table.min[0], table.min[1], 0.0],
            [table.max[0], table.min[1], 0.0],
            [table.max[0], table.max[1], 0.0],
            [table.min[0], table.max[1], 0.0],
            [table.min[0], table.min[1], 0.0],
        ];
        self.log_static(TABLE_ENTITY, &path_strip(&corners, &scene.name, SCENE_COLOR))?;
        let centres = scene
            .objects
            .iter()
            .map(|object| [object.position[0] as f32, object.position[1] as f32, (object.height / 2.0) as f32]);
        let labels = scene.objects.iter().map(|object| object.label.clone());
        let points = Points3D::new(centres)
            .with_radii(scene.objects.iter().map(|object| object.radius as f32))
            .with_labels(labels.clone())
            .with_colors([rgb(SCENE_COLOR)]);
        self.log_static(OBJECTS_ENTITY, &points)?;
        let circles = scene.objects.iter().map(|object| {
            (0..=CIRCLE_SEGMENTS).map(|step| {
                let angle = std::f64::consts::TAU * step as f64 / CIRCLE_SEGMENTS as f64;
                [
                    (object.position[0] + object.radius * angle.cos()) as f32,
                    (object.position[1] + object.radius * angle.sin()) as f32,
                    0.0,
                ]
            })
        });
        let footprints = LineStrips3D::new(circles.map(|circle| circle.collect::<Vec<_>>()))
            .with_labels(labels)
            .with_colors([rgb(SCENE_COLOR)])
            .with_radii([PATH_RADIUS / 2.0]);
        self.log_static(FOOTPRINTS_ENTITY, &footprints)
    }

    fn text(&self, entity: &'static str, level: &str, text: String) -> Result<(), RecordingError> {
        self.log(entity, &TextLog::new(text).with_level(level))
    }

    fn log(&self, entity: &'static str, data: &impl rerun::AsComponents) -> Result<(), RecordingError> {
        self.stream.log(entity, data).map_err(|error| RecordingError::Log { entity, reason: error.to_string() })
    }

    fn log_static(&self, entity: &'static str, data: &impl rerun::AsComponents) -> Result<(), RecordingError> {
        self.stream.log_static(entity, data).map_err(|error| RecordingError::Log { entity, reason: error.to_string() })
    }
}

/// One labelled line strip through `waypoints`.
fn path_strip(waypoints: &[Waypoint], label: &str, color: [u8; 3]) -> LineStrips3D {
    let strip: Vec<[f32; 3]> = waypoints.iter().map(|p| [p[0] as f32, p[1] as f32, p[2] as f32]).collect();
    LineStrips3D::new([strip]).with_labels([label.to_owned()]).with_colors([rgb(color)]).with_radii([PATH_RADIUS])
}

/// The gRPC sink for a live viewer, or `None` when the recording is file-only.
fn live_sink(live: &LiveViewer) -> Result<Option<GrpcSink>, RecordingError> {
    let url = match live {
        LiveViewer::Off => return Ok(None),
        LiveViewer::Spawn => {
            let spawned = rerun::spawn(&rerun::SpawnOptions::default())
                .map_err(|error| RecordingError::Spawn(error.to_string()))?;
            format!("rerun+http://127.0.0.1:{}/proxy", spawned.port)
        }
        LiveViewer::Connect(address) => viewer_url(address),
    };
    let uri: ProxyUri = url.parse().map_err(|error: rerun::external::re_uri::Error| RecordingError::Address {
        address: match live {
            LiveViewer::Connect(address) => address.clone(),
            _ => url.clone(),
        },
        reason: error.to_string(),
    })?;
    Ok(Some(GrpcSink::new(uri)))
}

/// One speed factor per waypoint of `path`: `speed`'s (logged empty when all are the default).
fn factors_of(path: &[Waypoint], speed: &[f64]) -> Vec<f64> {
    (0..path.len()).map(|index| speed.get(index).copied().unwrap_or(1.0)).collect()
}

/// The colour of a waypoint at speed `factor`: the proposal's at the default speed, blending
/// into [`SLOW_COLOR`] down to half of it and into [`FAST_COLOR`] up to one and a half times it.
fn speed_color(factor: f64) -> [u8; 3] {
    let change = ((factor - 1.0) / FULL_SPEED_CHANGE).clamp(-1.0, 1.0);
    let towards = if change < 0.0 { SLOW_COLOR } else { FAST_COLOR };
    let share = change.abs();
    std::array::from_fn(|channel| {
        let (from, to) = (f64::from(PROPOSAL_COLOR[channel]), f64::from(towards[channel]));
        (from + share * (to - from)).round() as u8
    })
}

fn rgb([red, green, blue]: [u8; 3]) -> Color {
    Color::from_rgb(red, green, blue)
}

/// `HOST:PORT` as a Rerun proxy URL; a full URL is kept as given.
fn viewer_url(address: &str) -> String {
    if address.contains("://") { address.to_owned() } else { format!("rerun+http://{address}/proxy") }
}

#[cfg(test)]
mod tests {
    use std::process::Command;

    use super::*;
    use reshaper::model::StageTimings;

    use crate::logs::session::{Interface, NameCorrection};

    /// The stock `rerun` CLI on `PATH`, or a panic saying how to install it.
    fn rerun_cli() -> PathBuf {
        std::env::var_os("PATH")
            .iter()
            .flat_map(std::env::split_paths)
            .map(|dir| dir.join("rerun"))
            .find(|candidate| candidate.is_file())
            .expect("the Rerun CLI `rerun` is not on PATH: install it with `python3 -m pip install rerun-sdk==0.36.3`")
    }

    /// Runs the Rerun CLI with its usage analytics off (nothing may leave the machine).
    fn run_rerun(args: &[&std::ffi::OsStr]) -> std::process::Output {
        let output = Command::new(rerun_cli()).args(args).env("CI", "1").output().expect("the rerun CLI starts");
        assert!(
            output.status.success(),
            "rerun {args:?} failed ({})\nstdout:\n{}\nstderr:\n{}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        );
        output
    }

    fn record(t_ms: u64, event: Event) -> Record {
        Record {
            t_ms,
            wall: "2026-05-04T09:30:00.000Z".into(),
            participant: "P01".into(),
            interface: Interface::Nl,
            trial: 1,
            event,
        }
    }

    fn a_whole_session(scene_path: &Trajectory) -> Vec<Record> {
        let original = scene_path.waypoints().to_vec();
        let mut reshaped = original.clone();
        reshaped[2][1] -= 0.05;
        reshaped[1][2] += 0.06;
        vec![
            record(
                0,
                Event::SessionStart { scene: "bartender".into(), tool_version: "0.1.0".into(), session_id: None },
            ),
            record(0, Event::TrialStart),
            record(1_000, Event::Command { input: CommandInput::Audio { file: "recordings/away.wav".into() } }),
            record(
                2_000,
                Event::Transcript {
                    heard: "stay away from the crystal glass".into(),
                    corrected: "stay away from the crystal glasses".into(),
                    corrections: vec![NameCorrection {
                        heard: "crystal glass".into(),
                        corrected: "crystal glasses".into(),
                    }],
                },
            ),
            record(
                2_500,
                Event::Proposal {
                    iteration: 1,
                    command: "stay away from the crystal glasses".into(),
                    original,
                    reshaped: reshaped.clone(),
                    speed: vec![1.0, 1.0, 0.8, 0.55, 0.55, 0.55, 0.8, 1.0, 1.0],
                    original_speed: vec![0.8; 9],
                    target: Some("crystal glasses".into()),
                    similarity: Some(0.93),
                    timing: StageTimings {
                        encode: 11.0,
                        decode: 25.0,
                        refine: 0.0,
                        follow: 0.0,
                        resample: 0.0,
                        total: 38.5,
                    },
                    unknown_target: None,
                    notes: Vec::new(),
                },
            ),
            record(2_600, Event::Safety { ok: true, violations: vec![] }),
            record(4_000, Event::Confirm { iteration: 1 }),
            record(4_100, Event::Send { iteration: 1, waypoints: reshaped.len() }),
            record(
                9_000,
                Event::Outcome { result: ExecutionResult::Succeeded { duration_ms: 4_800 }, executed: reshaped },
            ),
            record(10_000, Event::TrialMarked { result: TrialMark::Success }),
            record(10_500, Event::SessionEnd),
        ]
    }

    #[test]
    fn a_recorded_session_verifies_with_the_stock_cli_and_holds_every_entity() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("P01_nl.rrd");
        let scene = Scene::demo();
        let scene_path = scene.trajectory().expect("the demo scene has waypoints").clone();
        let mut recorder = Recorder::create(&path, &scene, &scene_path, &LiveViewer::Off).unwrap();
        for record in a_whole_session(&scene_path) {
            recorder.record(&record).unwrap();
        }
        recorder.finish().unwrap();

        run_rerun(&["rrd".as_ref(), "verify".as_ref(), path.as_os_str()]);
        let printed = run_rerun(&["rrd".as_ref(), "print".as_ref(), path.as_os_str()]);
        let printed = String::from_utf8_lossy(&printed.stdout);
        for entity in [
            TABLE_ENTITY,
            OBJECTS_ENTITY,
            FOOTPRINTS_ENTITY,
            ORIGINAL_ENTITY,
            PROPOSAL_ENTITY,
            PROPOSAL_SPEED_POINTS_ENTITY,
            PROPOSAL_SPEED_ENTITY,
            EXECUTED_ENTITY,
            COMMANDS_ENTITY,
            TRANSCRIPTS_ENTITY,
            SAFETY_ENTITY,
            OPERATOR_ENTITY,
            ROBOT_ENTITY,
            STUDY_ENTITY,
            ENCODE_LATENCY_ENTITY,
            DECODE_LATENCY_ENTITY,
            TOTAL_LATENCY_ENTITY,
            EXECUTION_DURATION_ENTITY,
        ] {
            assert!(printed.contains(&format!("/{entity}")), "{entity} is missing from `rerun rrd print`:\n{printed}");
        }
        let proposal_chunks = entity_data(&path, PROPOSAL_ENTITY);
        for timeline in ["session_time", "iteration", "trial"] {
            assert!(
                proposal_chunks.contains(&format!("index_name: {timeline}")),
                "the proposal is not on the {timeline} timeline:\n{proposal_chunks}"
            );
        }
        assert!(proposal_chunks.contains("[0.41, -0.31, 0.28]"), "the raised waypoint, in 3-D:\n{proposal_chunks}");
        let speed = entity_data(&path, PROPOSAL_SPEED_ENTITY);
        assert!(speed.contains("[1.0, 1.0, 0.8, 0.55, 0.55, 0.55, 0.8, 1.0, 1.0]"), "the speed factors:\n{speed}");
    }

    /// What `rerun rrd print -vvv` shows of `entity` in the recording at `path`: its chunks'
    /// headers and data.
    fn entity_data(path: &Path, entity: &str) -> String {
        let printed = run_rerun(&[
            "rrd".as_ref(),
            "print".as_ref(),
            "-vvv".as_ref(),
            "--entity".as_ref(),
            format!("/{entity}").as_ref(),
            path.as_os_str(),
        ]);
        String::from_utf8_lossy(&printed.stdout).into_owned()
    }

    #[test]
    fn a_waypoint_is_bluer_the_slower_and_redder_the_faster_it_runs() {
        assert_eq!(speed_color(1.0), PROPOSAL_COLOR);
        assert_eq!((speed_color(0.5), speed_color(0.2)), (SLOW_COLOR, SLOW_COLOR));
        assert_eq!((speed_color(1.5), speed_color(2.0)), (FAST_COLOR, FAST_COLOR));
        let (slowed, sped_up) = (speed_color(0.75), speed_color(1.25));
        assert!(slowed[2] > PROPOSAL_COLOR[2] && slowed[2] < SLOW_COLOR[2], "{slowed:?}");
        assert!(sped_up[1] < PROPOSAL_COLOR[1] && sped_up[1] > FAST_COLOR[1], "{sped_up:?}");
    }

    #[test]
    fn a_viewer_address_that_is_not_a_proxy_url_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let scene = Scene::demo();
        let scene_path = scene.trajectory().unwrap().clone();
        let live = LiveViewer::Connect("ftp://127.0.0.1:9876".into());
        let error = Recorder::create(&dir.path().join("x.rrd"), &scene, &scene_path, &live).err().unwrap();
        assert!(
            matches!(&error, RecordingError::Address { address, .. } if address == "ftp://127.0.0.1:9876"),
            "{error}"
        );
    }

    #[test]
    fn a_host_and_port_become_a_proxy_url() {
        assert_eq!(viewer_url("127.0.0.1:9876"), "rerun+http://127.0.0.1:9876/proxy");
        assert_eq!(viewer_url("rerun+http://10.0.0.2:9000/proxy"), "rerun+http://10.0.0.2:9000/proxy");
    }

    #[test]
    fn a_recording_in_a_missing_directory_is_an_error_naming_the_file() {
        let scene = Scene::demo();
        let scene_path = scene.trajectory().unwrap().clone();
        let path = Path::new("/nonexistent-sayshape-dir/session.rrd");
        let error = Recorder::create(path, &scene, &scene_path, &LiveViewer::Off).err().unwrap();
        assert!(error.to_string().contains("/nonexistent-sayshape-dir/session.rrd"), "{error}");
    }
}
