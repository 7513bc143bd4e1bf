//! Playing a script: each step becomes the actions the keys would produce, applied to the
//! console's app with the real services, the session log and the Rerun recording; the player
//! then waits for the answers the step needs and checks what the step expects.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use super::{
    DidYouSayAnswer, MarkExpectation, OutcomeExpectation, SafetyExpectation, Script, ScriptReport, Step, StepFailed,
};
use crate::core::action::{Action, TranscriptAnswer, TrialResult};
use crate::core::app::App;
use crate::core::boundary::Services;
use crate::core::driver;
use crate::core::messages::{ExecutionId, HandMove, LinkState, Outcome};
use crate::core::queue::ActionQueue;
use crate::core::state::{ReshapeState, SpeechState, Status, StudyLabels};
use crate::logs::Journal;
use crate::pipeline::interface_paths::CostWeights;
use crate::services::WavQueue;
use crate::strings;
use crate::study::plan::StudyPlan;
use crate::study::questionnaire::Questionnaire;
use crate::wiring::{AudioInput, Console, ConsoleBuilder, LogOptions, ServiceOptions};

/// How long a reshape may take (the first one loads the model).
const RESHAPE_TIMEOUT: Duration = Duration::from_secs(300);
/// How long a transcription may take (the first one loads the whisper model).
const SPEECH_TIMEOUT: Duration = Duration::from_secs(300);
/// How long the robot link may take to connect.
const CONNECT_TIMEOUT: Duration = Duration::from_secs(60);
/// How long an execution may take.
const EXECUTION_TIMEOUT: Duration = Duration::from_secs(600);
/// How long the guiding hand may take for one push, and the recorder to hand its path back.
const HAND_TIMEOUT: Duration = Duration::from_secs(120);
/// How close the guiding hand must bring the flange to a point (m).
const HAND_TOLERANCE_M: f64 = 0.005;

/// Runs the script at `path` to its end with `services` (audio always from the script's WAV
/// files), logging as `logs` says. The session log and the recording are closed even when a
/// step fails; the error then names the step.
pub fn run(path: &Path, services: ServiceOptions, logs: &LogOptions) -> anyhow::Result<ScriptReport> {
    let script = Script::load(path)?;
    let base = path.parent().unwrap_or(Path::new("."));
    let scene = script.scene.as_ref().map(|scene| base.join(scene));
    let labels = StudyLabels {
        participant: script.participant.clone(),
        interface: script.interface,
        first_trial: script.first_trial,
    };
    let services = ServiceOptions { audio: AudioInput::WavFiles, ..services };
    let questionnaire = match &script.study {
        Some(study) => StudyPlan::load(&base.join(study))?.questionnaire,
        None => Questionnaire::default(),
    };
    let Console { runtime, mut app, queue, services, mut journal, wavs } =
        ConsoleBuilder::load(scene.as_deref(), labels)?.build(services, logs)?;
    app.set_study(questionnaire, None);
    let report = ScriptReport { log: journal.log_path(), recording: journal.recording_path() };
    let Some(wavs) = wavs else { anyhow::bail!("the script's speech service takes no WAV files") };
    let mut player = Player { app, queue, services, journal: &mut journal, wavs, base: base.to_owned(), sent: None };
    let played = runtime.block_on(async {
        for (index, step) in script.steps.iter().enumerate() {
            player.play(index + 1, step).await?;
        }
        anyhow::Ok(())
    });
    drop(player);
    let finished = journal.finish();
    played?;
    finished?;
    Ok(report)
}

/// Plays steps into the app.
struct Player<'a> {
    app: App,
    queue: ActionQueue,
    services: Services,
    journal: &'a mut Journal,
    wavs: WavQueue,
    base: PathBuf,
    /// The execution the last confirm sent, until a `wait_outcome` waited for it.
    sent: Option<ExecutionId>,
}

/// The step being played, for naming it when it fails.
#[derive(Clone, Copy)]
struct Playing {
    step: usize,
    name: &'static str,
}

impl Playing {
    fn failed(self, expected: impl Into<String>, seen: impl Into<String>) -> anyhow::Error {
        StepFailed { step: self.step, name: self.name, expected: expected.into(), seen: seen.into() }.into()
    }
}

impl Player<'_> {
    fn apply(&mut self, action: Action) -> anyhow::Result<()> {
        let reply = self.queue.sender();
        driver::apply(&mut self.app, action, &mut self.services, &reply, &mut *self.journal)?;
        Ok(())
    }

    /// Applies the services' answers until `done` holds, or fails after `limit`.
    async fn wait(
        &mut self,
        playing: Playing,
        expected: &str,
        limit: Duration,
        done: impl Fn(&App) -> bool,
    ) -> anyhow::Result<()> {
        let deadline = tokio::time::Instant::now() + limit;
        while !done(&self.app) {
            let action = self.next_answer(playing, expected, deadline, limit).await?;
            self.apply(action)?;
        }
        self.apply(Action::Tick(Instant::now()))
    }

    /// Applies the services' answers until one satisfies `wanted`, and returns it (applied).
    async fn wait_for_action(
        &mut self,
        playing: Playing,
        expected: &str,
        limit: Duration,
        wanted: impl Fn(&Action) -> bool,
    ) -> anyhow::Result<Action> {
        let deadline = tokio::time::Instant::now() + limit;
        loop {
            let action = self.next_answer(playing, expected, deadline, limit).await?;
            let found = wanted(&action).then(|| action.clone());
            self.apply(action)?;
            if let Some(found) = found {
                return Ok(found);
            }
        }
    }

    /// The next answer from the services, or the step's failure once `deadline` passes.
    async fn next_answer(
        &mut self,
        playing: Playing,
        expected: &str,
        deadline: tokio::time::Instant,
        limit: Duration,
    ) -> anyhow::Result<Action> {
        match tokio::time::timeout_at(deadline, self.queue.next()).await {
            Ok(Some(action)) => Ok(action),
            Ok(None) => Err(playing.failed(expected, "the console's queue closed")),
            Err(_) => Err(playing.failed(expected, format!("nothing happened for {} s", limit.as_secs()))),
        }
    }

    fn status(&self) -> String {
        match &self.app.state().status {
            Some(crate::core::state::Status::Said(status)) => format!("the console said '{status}'"),
            Some(other) => format!("the console showed {other:?}"),
            None => "the console said nothing".to_string(),
        }
    }

    /// Waits for the answer to the request the step's last action started; fails at once when
    /// that action started none (a proposal was still waiting, a stroke too short …).
    async fn wait_for_proposal(&mut self, playing: Playing) -> anyhow::Result<()> {
        if !matches!(self.app.state().reshape, ReshapeState::Running { .. }) {
            return Err(playing.failed("a request for a proposal", format!("none was made: {}", self.status())));
        }
        self.wait(playing, "a proposal", RESHAPE_TIMEOUT, |app| {
            !matches!(app.state().reshape, ReshapeState::Running { .. })
        })
        .await?;
        match &self.app.state().reshape {
            ReshapeState::Proposed { .. } => Ok(()),
            ReshapeState::Failed { reason, .. } => {
                Err(playing.failed("a proposal", format!("the reshaper failed: {reason}")))
            }
            _ => Err(playing.failed("a proposal", self.status())),
        }
    }

    /// Applies every answer that is already waiting (the link's `Connecting`, a late feedback),
    /// so a step starts from what the console knows now.
    fn catch_up(&mut self) -> anyhow::Result<()> {
        while let Some(action) = self.queue.try_next() {
            self.apply(action)?;
        }
        self.apply(Action::Tick(Instant::now()))
    }

    async fn play(&mut self, step: usize, todo: &Step) -> anyhow::Result<()> {
        let playing = Playing { step, name: todo.name() };
        self.catch_up()?;
        match todo {
            Step::Type { text } => {
                self.apply(Action::Submit(text.clone()))?;
                self.wait_for_proposal(playing).await
            }
            Step::Speak { file, hands_free } => self.speak(playing, file, *hands_free).await,
            Step::SetWeights { target, distance, left, right, front, back } => {
                let target = self.object(playing, target.as_deref(), "a scene object named")?.unwrap_or(0);
                let (distance, left, right, front, back) = (*distance, *left, *right, *front, *back);
                self.apply(Action::SetWeights(CostWeights { target, distance, left, right, front, back }))?;
                self.apply(Action::ProgOptimise)?;
                self.wait_for_proposal(playing).await
            }
            Step::Draw { points } => self.draw(playing, points).await,
            Step::Guide { points } => self.guide(playing, points).await,
            Step::ExpectTarget { object } => self.expect_target(playing, object),
            Step::PickTarget { object } => self.pick_target(playing, object).await,
            Step::ExpectSafety { result } => self.expect_safety(playing, *result),
            Step::Confirm => self.confirm(playing).await,
            Step::Reject => {
                if self.app.state().pending().is_none() {
                    return Err(playing.failed("a proposal to reject", "no proposal is pending"));
                }
                self.apply(Action::Reject)
            }
            Step::Undo | Step::Redo => {
                let before = self.app.state().history.current_index();
                self.apply(if *todo == Step::Undo { Action::Undo } else { Action::Redo })?;
                if self.app.state().history.current_index() == before {
                    return Err(playing.failed(format!("an accepted path to {}", playing.name), self.status()));
                }
                Ok(())
            }
            Step::WaitOutcome { expect } => self.wait_outcome(playing, *expect).await,
            Step::Mark { result } => self.mark(playing, *result),
            Step::DidYouSay { answer, text, file, if_asked } => {
                self.did_you_say(playing, *answer, text.as_deref(), file.as_deref(), *if_asked).await
            }
            Step::Rate { answers } => self.rate(playing, answers),
        }
    }

    /// The index of the scene object labelled `label` (`None` when no label is given).
    fn object(&self, playing: Playing, label: Option<&str>, expected: &str) -> anyhow::Result<Option<usize>> {
        let Some(label) = label else { return Ok(None) };
        let objects = &self.app.state().scene.objects;
        match objects.iter().position(|object| object.label == label) {
            Some(index) => Ok(Some(index)),
            None => {
                let known: Vec<&str> = objects.iter().map(|object| object.label.as_str()).collect();
                Err(playing.failed(format!("{expected} '{label}'"), format!("the scene has {}", known.join(", "))))
            }
        }
    }

    async fn speak(&mut self, playing: Playing, file: &Path, hands_free: bool) -> anyhow::Result<()> {
        if hands_free {
            self.wavs.stream(self.base.join(file));
            self.apply(Action::Talk)?;
        } else {
            self.wavs.queue(self.base.join(file));
            self.apply(Action::Talk)?;
            self.apply(Action::Talk)?;
        }
        self.submit_transcript(playing).await
    }

    /// Waits for the transcript of the capture that stopped; submits it and waits for the
    /// proposal, unless the console asks "did you say …?" (a `did_you_say` step answers).
    async fn submit_transcript(&mut self, playing: Playing) -> anyhow::Result<()> {
        let listening = |app: &App| {
            matches!(
                app.state().speech,
                SpeechState::Listening | SpeechState::HandsFree { .. } | SpeechState::Transcribing
            )
        };
        self.wait(playing, "a transcript", SPEECH_TIMEOUT, |app| !listening(app)).await?;
        let command = match &self.app.state().speech {
            SpeechState::Heard(transcript) => transcript.text.clone(),
            SpeechState::Asking(_) => return Ok(()),
            SpeechState::Failed(reason) => {
                return Err(playing.failed("a transcript", format!("speech failed: {reason}")));
            }
            other => return Err(playing.failed("a transcript", format!("speech is {other:?}"))),
        };
        self.apply(Action::Submit(command))?;
        self.wait_for_proposal(playing).await
    }

    /// Answers the open "did you say …?" with `answer`; without one it fails, unless `if_asked`
    /// and a proposal came at once.
    async fn did_you_say(
        &mut self,
        playing: Playing,
        answer: DidYouSayAnswer,
        text: Option<&str>,
        file: Option<&Path>,
        if_asked: bool,
    ) -> anyhow::Result<()> {
        if !matches!(self.app.state().speech, SpeechState::Asking(_)) {
            // Not asked: the transcript was submitted and its proposal stands.
            if if_asked && self.app.state().pending().is_some() {
                return Ok(());
            }
            let speech = format!("speech is {:?}", self.app.state().speech);
            return Err(playing.failed("\"did you say …?\" about a transcript", speech));
        }
        match answer {
            DidYouSayAnswer::Confirm => {
                self.apply(Action::AnswerTranscript(TranscriptAnswer::Confirm))?;
                self.wait_for_proposal(playing).await
            }
            DidYouSayAnswer::Edit => {
                let text = text.ok_or_else(|| playing.failed("the edited command (`text`)", "the step has none"))?;
                self.apply(Action::AnswerTranscript(TranscriptAnswer::Edit))?;
                self.apply(Action::Submit(text.to_string()))?;
                self.wait_for_proposal(playing).await
            }
            DidYouSayAnswer::Repeat => {
                let file =
                    file.ok_or_else(|| playing.failed("the WAV file to repeat (`file`)", "the step has none"))?;
                self.wavs.queue(self.base.join(file));
                self.apply(Action::AnswerTranscript(TranscriptAnswer::Repeat))?;
                self.apply(Action::Talk)?;
                self.submit_transcript(playing).await
            }
            DidYouSayAnswer::Discard => self.apply(Action::AnswerTranscript(TranscriptAnswer::Discard)),
        }
    }

    async fn draw(&mut self, playing: Playing, points: &[[f64; 2]]) -> anyhow::Result<()> {
        let Some((first, rest)) = points.split_first() else {
            return Err(playing.failed("a stroke", "the step has no points"));
        };
        self.apply(Action::DrawStart(*first))?;
        for point in rest {
            self.apply(Action::DrawTo(*point))?;
        }
        self.apply(Action::DrawEnd)?;
        self.wait_for_proposal(playing).await
    }

    async fn guide(&mut self, playing: Playing, points: &[[f64; 3]]) -> anyhow::Result<()> {
        let Some((first, rest)) = points.split_first() else {
            return Err(playing.failed("a guided path", "the step has no points"));
        };
        self.push_hand(playing, *first).await?;
        self.apply(Action::ToggleRecording)?;
        if !self.app.state().guide.recording {
            return Err(playing.failed("the recording started", self.status()));
        }
        for point in rest {
            self.push_hand(playing, *point).await?;
        }
        self.apply(Action::ToggleRecording)?;
        let answer = self
            .wait_for_action(playing, "the recorded path", HAND_TIMEOUT, |action| {
                matches!(action, Action::Recorded(_) | Action::GuideFailed(_))
            })
            .await?;
        if let Action::GuideFailed(reason) = answer {
            return Err(playing.failed("the recorded path", reason));
        }
        self.wait_for_proposal(playing).await
    }

    /// Pushes the hand to `point` and waits until it holds the flange there.
    async fn push_hand(&mut self, playing: Playing, point: [f64; 3]) -> anyhow::Result<()> {
        let expected = format!("the hand at ({:.3}, {:.3}, {:.3})", point[0], point[1], point[2]);
        self.apply(Action::PushHand(HandMove::To(point)))?;
        let answer = self
            .wait_for_action(playing, &expected, HAND_TIMEOUT, |action| {
                matches!(action, Action::HandSettled(_) | Action::GuideFailed(_))
            })
            .await?;
        match answer {
            Action::HandSettled(report) => match report.blocked {
                Some(reason) => {
                    Err(playing.failed(expected, format!("the arm stopped at {:.3?}: {reason}", report.position)))
                }
                None if reshaper::trajectory::distance(&report.position, &point) > HAND_TOLERANCE_M => {
                    Err(playing.failed(expected, format!("the hand holds the flange at {:.3?}", report.position)))
                }
                None => Ok(()),
            },
            Action::GuideFailed(reason) => Err(playing.failed(expected, reason)),
            _ => Err(playing.failed(expected, self.status())),
        }
    }

    fn expect_target(&self, playing: Playing, object: &str) -> anyhow::Result<()> {
        let expected = format!("target '{object}'");
        let Some(proposal) = self.app.state().pending() else {
            return Err(playing.failed(expected, "no proposal is pending"));
        };
        match &proposal.target {
            Some(target) if target.label == object => Ok(()),
            Some(target) => Err(playing.failed(
                expected,
                match target.similarity {
                    Some(similarity) => {
                        format!("the proposal is about '{}' (similarity {similarity:.2})", target.label)
                    }
                    None => format!("the proposal is about '{}'", target.label),
                },
            )),
            None => Err(playing.failed(expected, "the proposal is about no object")),
        }
    }

    async fn pick_target(&mut self, playing: Playing, object: &str) -> anyhow::Result<()> {
        let expected = format!("a proposal asking which object is meant, answered with '{object}'");
        let Some(index) = self.app.state().scene.objects.iter().position(|o| o.label == object) else {
            return Err(playing.failed(expected, format!("the scene has no object '{object}'")));
        };
        match self.app.state().pending() {
            Some(proposal) if proposal.unknown_target.is_some() => {}
            Some(_) => return Err(playing.failed(expected, "the proposal's object is in the scene")),
            None => return Err(playing.failed(expected, "no proposal is pending")),
        }
        self.apply(Action::PickTarget(index))?;
        self.wait_for_proposal(playing).await
    }

    fn expect_safety(&self, playing: Playing, result: SafetyExpectation) -> anyhow::Result<()> {
        let expected = match result {
            SafetyExpectation::Ok => "safety ok",
            SafetyExpectation::Violation => "a safety violation",
        };
        match self.app.state().pending() {
            Some(proposal) if proposal.safety.is_ok() == (result == SafetyExpectation::Ok) => Ok(()),
            Some(proposal) if proposal.safety.is_ok() => Err(playing.failed(expected, "the safety check passed")),
            Some(proposal) => {
                Err(playing
                    .failed(expected, format!("the safety check found: {}", proposal.safety.messages().join("; "))))
            }
            None => Err(playing.failed(expected, "no proposal is pending")),
        }
    }

    async fn confirm(&mut self, playing: Playing) -> anyhow::Result<()> {
        let connected = "a connected robot";
        self.wait(playing, connected, CONNECT_TIMEOUT, |app| app.state().robot.link != LinkState::Connecting).await?;
        match &self.app.state().robot.link {
            LinkState::Disconnected => return Err(playing.failed(connected, "no robot link is plugged in")),
            LinkState::Lost { reason } => {
                return Err(playing.failed(connected, format!("the robot link is lost: {reason}")));
            }
            LinkState::Connecting | LinkState::Connected { .. } => {}
        }
        let before = self.app.state().robot.running.as_ref().map(|running| running.id);
        self.apply(Action::Confirm)?;
        match &self.app.state().robot.running {
            Some(running) if Some(running.id) != before => {
                self.sent = Some(running.id);
                Ok(())
            }
            _ => Err(playing.failed("the proposal sent to the robot", self.status())),
        }
    }

    async fn wait_outcome(&mut self, playing: Playing, expect: OutcomeExpectation) -> anyhow::Result<()> {
        let ended = "the execution's end";
        let Some(sent) = self.sent.take() else {
            return Err(playing.failed(ended, "nothing was sent since the last wait_outcome"));
        };
        let running = |app: &App| app.state().robot.running.as_ref().is_some_and(|running| running.id == sent);
        self.wait(playing, ended, EXECUTION_TIMEOUT, |app| !running(app)).await?;
        let outcome = self.app.state().robot.last_outcome.clone();
        let matches = matches!(
            (&outcome, expect),
            (Some(Outcome::Succeeded { .. }), OutcomeExpectation::Succeeded)
                | (Some(Outcome::Cancelled), OutcomeExpectation::Cancelled)
                | (Some(Outcome::Failed { .. }), OutcomeExpectation::Failed)
                | (Some(Outcome::Refused { .. }), OutcomeExpectation::Refused)
        );
        if matches {
            return Ok(());
        }
        let seen = match outcome {
            Some(Outcome::Refused { violations }) => format!(
                "the execution ended Refused: {}",
                violations.iter().map(|violation| violation.message()).collect::<Vec<_>>().join("; ")
            ),
            Some(outcome) => format!("the execution ended {outcome:?}"),
            None => "no execution ran".to_string(),
        };
        Err(playing.failed(format!("the outcome {expect:?}").to_lowercase(), seen))
    }

    fn rate(&mut self, playing: Playing, answers: &BTreeMap<String, u8>) -> anyhow::Result<()> {
        let given: Vec<(String, u8)> = answers.iter().map(|(item, value)| (item.clone(), *value)).collect();
        let expected = "answers to the questionnaire";
        let values = self.app.state().study.questionnaire.values_by_id(&given);
        self.apply(Action::Rate(values.map_err(|error| playing.failed(expected, error.to_string()))?))?;
        match &self.app.state().status {
            Some(Status::Said(said)) if said == strings::STATUS_RATED => Ok(()),
            _ => Err(playing.failed(expected, self.status())),
        }
    }

    fn mark(&mut self, playing: Playing, result: MarkExpectation) -> anyhow::Result<()> {
        let before = self.app.state().study.finished.len();
        self.apply(Action::MarkTrial(match result {
            MarkExpectation::Success => TrialResult::Success,
            MarkExpectation::Failure => TrialResult::Failure,
        }))?;
        if self.app.state().study.finished.len() == before {
            return Err(playing.failed("the trial marked", self.status()));
        }
        Ok(())
    }
}
