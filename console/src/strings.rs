//! Every user-facing string of the console, in one place.

/// Help text of the submit key.
pub const KEY_SUBMIT: &str = "reshape";
/// Help text of the older-command key.
pub const KEY_HISTORY_OLDER: &str = "older";
/// Help text of the newer-command key.
pub const KEY_HISTORY_NEWER: &str = "newer";
/// Help text of the push-to-talk key.
pub const KEY_TALK: &str = "talk";
/// Help text of the undo key.
pub const KEY_UNDO: &str = "undo";
/// Help text of the redo key.
pub const KEY_REDO: &str = "redo";
/// Help text of the cancel key.
pub const KEY_CANCEL_EXECUTION: &str = "stop robot";
/// Help text of the trial-success key.
pub const KEY_MARK_SUCCESS: &str = "trial ok";
/// Help text of the trial-failure key.
pub const KEY_MARK_FAILURE: &str = "trial failed";
/// Help bar: open the help screen.
pub const KEY_HELP: &str = "help";
/// Help screen: its title.
pub const HELP_TITLE: &str = "Keys";
/// Help screen: the heading of the keys that work now.
pub const HELP_NOW: &str = "Now";
/// Help screen: how to close it.
pub const HELP_CLOSE: &str = "any key closes this screen";
/// Help bar: open the questionnaire.
pub const KEY_ASK_RATINGS: &str = "questionnaire";
/// Help bar, questionnaire: the next item.
pub const KEY_RATE_NEXT: &str = "next item";
/// Help bar, questionnaire: the previous item.
pub const KEY_RATE_PREVIOUS: &str = "previous item";
/// Help bar, questionnaire: record the answers.
pub const KEY_RATE_SUBMIT: &str = "record answers";
/// Questionnaire popup: its title.
pub const QUESTIONNAIRE_TITLE: &str = "Questionnaire";
/// Questionnaire popup: how to answer (followed by the scale).
pub const QUESTIONNAIRE_HOW: &str = "Type the answer for the highlighted item:";
/// Questionnaire popup: what the scale's ends mean.
pub const QUESTIONNAIRE_SCALE_ENDS: &str = "(lowest = strongly disagree, highest = strongly agree)";
/// Questionnaire popup: items still without an answer.
pub const QUESTIONNAIRE_UNANSWERED: &str = "unanswered";
/// Study panel: the plan's block, before "n/m".
pub const STUDY_BLOCK: &str = "block";
/// Study panel: after the count of marked trials of the block.
pub const STUDY_TRIALS_MARKED: &str = "done";
/// Study panel: the plan's next interface.
pub const STUDY_NEXT: &str = "next";
/// Study panel: the plan's last block.
pub const STUDY_LAST_BLOCK: &str = "last block";
/// Help text of the quit key.
pub const KEY_QUIT: &str = "quit";
/// Help text of the send key.
pub const KEY_SEND: &str = "send to robot";
/// Help text of the reject key.
pub const KEY_REJECT: &str = "reject";
/// Help text of the edit key.
pub const KEY_EDIT: &str = "edit command";

/// Title of the scene plot, before the scene's name.
pub const PLOT_TITLE: &str = "Scene";
/// Legend entry of the original path.
pub const LEGEND_ORIGINAL: &str = "original";
/// Legend entry of the proposal.
pub const LEGEND_PROPOSAL: &str = "proposal";
/// Legend entry of the executed path.
pub const LEGEND_EXECUTED: &str = "executed";
/// Label of the robot base on the plot.
pub const PLOT_ROBOT_BASE: &str = "robot";

/// Title of the command line.
pub const COMMAND_TITLE: &str = "Command";
/// The prompt before the typed text.
pub const COMMAND_PROMPT: &str = "> ";
/// Shown in an empty command line.
pub const COMMAND_HINT: &str = "type a correction, e.g. \"stay further away from the glasses\"";
/// Speech: capturing.
pub const SPEECH_LISTENING: &str = "listening… press the talk key again to stop";
/// Hands-free speech: listening, nobody speaks yet.
pub const SPEECH_HANDS_FREE_WAITING: &str = "hands-free: waiting for speech";
/// Hands-free speech: capturing until a pause.
pub const SPEECH_HANDS_FREE_SPEAKING: &str = "hands-free: hearing speech, pause to end";
/// Speech: transcribing.
pub const SPEECH_TRANSCRIBING: &str = "transcribing…";
/// Speech: what was heard, before the raw text.
pub const SPEECH_HEARD: &str = "heard";
/// Speech: failure, before the reason.
pub const SPEECH_FAILED: &str = "speech failed";
/// The question about a low-confidence transcript, before the transcript in quotes.
pub const SPEECH_ASK: &str = "did you say";
/// The answers to "did you say …?", each after its keys.
pub const SPEECH_ASK_ANSWERS: [&str; 4] = ["yes", "edit", "say again", "drop"];

/// Title of the proposal panel.
pub const PROPOSAL_TITLE: &str = "Proposal";
/// The proposal panel before any command.
pub const PROPOSAL_IDLE: &str = "No proposal. Type a command and press Enter.";
/// The proposal panel while reshaping, before the command.
pub const PROPOSAL_RUNNING: &str = "reshaping";
/// The proposal panel after a failure, before the reason.
pub const PROPOSAL_FAILED: &str = "could not reshape";
/// Label of the target object.
pub const PROPOSAL_TARGET: &str = "target";
/// Label of the latency line.
pub const PROPOSAL_LATENCY: &str = "latency";
/// A latency under one millisecond.
pub const LATENCY_UNDER_1_MS: &str = "< 1 ms";
/// Label of the safety line.
pub const PROPOSAL_SAFETY: &str = "safety";
/// Safety verdict: no violation.
pub const SAFETY_OK: &str = "ok";
/// Safety verdict: violations, after their count.
pub const SAFETY_VIOLATIONS: &str = "violation(s)";
/// Label of the per-object similarities.
pub const PROPOSAL_SIMILARITIES: &str = "objects";

/// Ends a line cut to fit its panel.
pub const ELLIPSIS: &str = "…";
/// Title of the history panel.
pub const HISTORY_TITLE: &str = "Accepted paths";
/// The scene's own path in the history.
pub const HISTORY_SCENE_PATH: &str = "scene path";

/// Title of the robot panel.
pub const ROBOT_TITLE: &str = "Robot";
/// Label of the link state.
pub const ROBOT_LINK: &str = "link";
/// Link state: disconnected.
pub const LINK_DISCONNECTED: &str = "not connected";
/// Link state: connecting.
pub const LINK_CONNECTING: &str = "connecting…";
/// Robot panel: the controller was lost (the reason follows).
pub const LINK_LOST: &str = "lost";
/// The robot is idle.
pub const ROBOT_IDLE: &str = "idle";
/// Label of the last outcome.
pub const ROBOT_LAST: &str = "last";
/// Outcome: success.
pub const OUTCOME_SUCCEEDED: &str = "succeeded";
/// Outcome: cancelled.
pub const OUTCOME_CANCELLED: &str = "cancelled";
/// Outcome: failure.
pub const OUTCOME_FAILED: &str = "failed";
/// Outcome: refused by the last safety check.
pub const OUTCOME_REFUSED: &str = "refused";

/// Title of the study panel.
pub const STUDY_TITLE: &str = "Study";
/// Label of the trial number.
pub const STUDY_TRIAL: &str = "trial";
/// Label of the iteration count.
pub const STUDY_ITERATIONS: &str = "iterations";
/// Label of the previous trial's result.
pub const STUDY_LAST_TRIAL: &str = "last";
/// A trial marked a success.
pub const TRIAL_SUCCESS: &str = "success";
/// A trial marked a failure.
pub const TRIAL_FAILURE: &str = "failure";

/// Title of the confirmation popup.
pub const CONFIRM_TITLE: &str = "Send this path to the robot?";
/// Shown when safety violations block sending, after their count.
pub const CONFIRM_BLOCKED: &str = "safety violation(s): sending is blocked";
/// Before the numbered objects when the command's object is not in the scene.
pub const CONFIRM_PICK: &str = "which object did you mean?";

/// Status: a command was empty.
pub const STATUS_EMPTY_COMMAND: &str = "nothing to reshape: the command is empty";
/// Status: the proposal was sent.
pub const STATUS_SENT: &str = "sent to the robot; the proposal is the new original";
/// Status: the robot followed the path, before the trial-marking keys.
pub const STATUS_EXECUTED: &str = "done: correct again, or";
/// Status: the proposal was rejected.
pub const STATUS_REJECTED: &str = "rejected: the original is unchanged";
/// Status: edit the command.
pub const STATUS_EDIT: &str = "edit the command and press Enter";
/// Status: answer the proposal before another command.
pub const STATUS_ANSWER_FIRST: &str = "answer the proposal first: send, reject or edit";
/// Status: sending refused because of violations, after their count.
pub const STATUS_BLOCKED: &str = "safety violation(s): this path cannot be sent";
/// Status when sending a proposal whose object is not in the scene.
pub const STATUS_PICK_TARGET: &str = "the command's object is not in the scene: pick one (1-9) or reject";
/// Status after the operator picked the object a command is about (the label follows).
pub const STATUS_TARGET_PICKED: &str = "reshaping again about";
/// Status when a trial is marked whose number is the largest there is.
pub const STATUS_NO_NEXT_TRIAL: &str = "this trial number is the last one: start a new session to go on";
/// Status after a confirm while the robot link is not connected.
pub const STATUS_NOT_CONNECTED: &str = "the robot is not connected; nothing was sent";
/// Status: the robot is moving.
pub const STATUS_ROBOT_BUSY: &str = "the robot is still moving: wait, or press the stop key";
/// Status: undone.
pub const STATUS_UNDONE: &str = "undone: the previous path is the original again";
/// Status: redone.
pub const STATUS_REDONE: &str = "redone: the accepted path is the original again";
/// Status: nothing to undo.
pub const STATUS_NOTHING_TO_UNDO: &str = "nothing to undo";
/// Status: nothing to redo.
pub const STATUS_NOTHING_TO_REDO: &str = "nothing to redo";
/// Status: nothing to cancel.
pub const STATUS_NOTHING_RUNNING: &str = "the robot is not moving";
/// Status: cancelling.
pub const STATUS_CANCELLING: &str = "stopping the robot…";
/// Status: still transcribing.
pub const STATUS_STILL_TRANSCRIBING: &str = "still transcribing the last command";
/// Status: the questionnaire's answers were logged.
pub const STATUS_RATED: &str = "Answers recorded.";
/// Status: trial marked, before the trial number.
pub const STATUS_TRIAL_MARKED: &str = "marked trial";

/// A service is missing: reshaping.
pub const NO_RESHAPER: &str = "no reshaping model is loaded";
/// A service is missing: speech.
pub const NO_SPEECH: &str = "no speech model is loaded";
/// A service is missing: robot.
pub const NO_ROBOT: &str = "no robot link is connected";

/// Help text of the Prog next-weight key.
pub const KEY_PROG_NEXT: &str = "next weight";
/// Help text of the Prog previous-weight key.
pub const KEY_PROG_PREVIOUS: &str = "previous";
/// Help text of the Prog increase key.
pub const KEY_PROG_INCREASE: &str = "raise";
/// Help text of the Prog decrease key.
pub const KEY_PROG_DECREASE: &str = "lower";
/// Help text of the Prog optimise key.
pub const KEY_PROG_OPTIMISE: &str = "optimise";
/// Help text of the Draw clear key.
pub const KEY_DRAW_CLEAR: &str = "clear drawing";
/// Help text of the hand push keys.
pub const KEY_HAND_PUSH: &str = "push hand";
/// Help text of the hand raise / lower keys.
pub const KEY_HAND_LIFT: &str = "up/down";
/// Help text of the hand-to-start key.
pub const KEY_HAND_TO_START: &str = "hand to start";
/// Help text of the record key.
pub const KEY_RECORD: &str = "record/stop";

/// Title of the Prog weights panel.
pub const PROG_TITLE: &str = "Weights (CHOMP cost)";
/// Prog: label of the target object.
pub const PROG_TARGET: &str = "target";
/// Prog: label of the distance weight.
pub const PROG_DISTANCE: &str = "distance";
/// Prog: a positive distance weight.
pub const PROG_FURTHER: &str = "further";
/// Prog: a negative distance weight.
pub const PROG_CLOSER: &str = "closer";
/// Prog: labels of the direction weights, in the optimiser's order.
pub const PROG_DIRECTIONS: [&str; 4] = ["left", "right", "front", "back"];

/// Title of the Draw panel.
pub const DRAW_TITLE: &str = "Draw";
/// Draw: what to do, before any stroke.
pub const DRAW_HINT: &str = "drag on the plot with the mouse from S to G; release to propose";
/// Draw: while drawing, before the point count.
pub const DRAW_DRAWING: &str = "drawing…";
/// Draw: after a stroke, before its point count.
pub const DRAW_STROKE: &str = "stroke";
/// Draw: the command text of a drawn proposal, before its point count.
pub const DRAWN_PATH: &str = "drawn path";
/// Status: a click outside the table.
pub const STATUS_DRAW_OFF_TABLE: &str = "start the stroke on the table";
/// Status: a stroke too short to be a path.
pub const STATUS_DRAW_TOO_SHORT: &str = "the stroke is too short: drag from S to G";

/// Title of the Kinesthetic panel.
pub const GUIDE_TITLE: &str = "Guide the arm";
/// Kinesthetic: what to do, before recording.
pub const GUIDE_HINT: &str = "Home takes the hand to S; Space records while you push the arm to G";
/// Kinesthetic: while recording, before the sample count.
pub const GUIDE_RECORDING: &str = "● recording /joint_states";
/// Kinesthetic: label of the hand position.
pub const GUIDE_HAND: &str = "hand";
/// Kinesthetic: the command text of a guided proposal, before its sample count.
pub const GUIDED_PATH: &str = "guided path";
/// Status: recording started, before the record key.
pub const STATUS_RECORDING: &str = "recording: push the arm along the new path to G, then stop with";
/// Status: recording stopped, the path is being made.
pub const STATUS_RECORDED: &str = "recording stopped: making the proposal";
/// Status: stop recording before something else.
pub const STATUS_STOP_RECORDING_FIRST: &str = "stop the recording first";
/// Status: the hand could not follow, before the reason.
pub const STATUS_HAND_BLOCKED: &str = "the arm cannot follow the hand";

/// A service is missing: manual paths.
pub const NO_PATHS: &str = "no path service is running";
/// A service is missing: the guiding hand.
pub const NO_GUIDE: &str = "no guiding hand or joint-state recorder is connected";
/// The start of the path on the plot (Draw and Kinesthetic).
pub const PLOT_START: &str = "S";
/// The goal of the path on the plot (Draw and Kinesthetic).
pub const PLOT_GOAL: &str = "G";
/// The guiding hand on the plot.
pub const PLOT_HAND: &str = "●";
/// The proposal panel before any proposal, Prog.
pub const PROPOSAL_IDLE_PROG: &str = "No proposal. Set the weights below and press Enter to optimise the path.";
/// The proposal panel before any proposal, Draw.
pub const PROPOSAL_IDLE_DRAW: &str = "No proposal. Draw the new path on the plot with the mouse.";
/// The proposal panel before any proposal, Kinesthetic.
pub const PROPOSAL_IDLE_GUIDE: &str = "No proposal. Guide the arm along the new path while recording.";
/// The label of the proposal's notes in its panel (what it changes).
pub const PROPOSAL_NOTES: &str = "changes";
/// The title of the height and speed panel under the plot.
pub const PROFILE_TITLE: &str = "Height and speed along the path";
/// Its height axis (centimetres).
pub const PROFILE_HEIGHT: &str = "z cm";
/// Its speed axis (factors of the robot's default speed).
pub const PROFILE_SPEED: &str = "speed";
/// Its distance axis, after the range in centimetres.
pub const PROFILE_DISTANCE: &str = "along the path";
