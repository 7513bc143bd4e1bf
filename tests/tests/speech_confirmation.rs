//! Speech at the cell through the real binary: a low-confidence transcript is reshaped only after
//! the script answers "did you say …?", a confident one is heard hands-free, and a script that
//! confirms a proposal while the question is open fails. The scripts start DDS, so they run in a
//! private network namespace.

use robot_link::isolation;
use sayshape_e2e::{event_kinds, files_with_extension, replay_script, run_err, sayshape, workspace_root};

const SCRIPT: &str = "recordings/scripts/bartender_speech.toml";

#[test]
fn unsure_transcripts_wait_for_the_answer_and_a_hands_free_one_is_sent() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    replay_script(SCRIPT, out.path());
    let logs = files_with_extension(out.path(), "jsonl");
    let log = std::fs::read_to_string(&logs[0]).unwrap();
    let kinds = event_kinds(&log, &["transcript", "command", "proposal", "send"]);
    let expected = [
        "command",
        "transcript",
        "proposal", // confirmed as heard
        "command",
        "transcript",
        "command",
        "proposal", // edited: the typed text is the command
        "command",
        "transcript",
        "proposal",
        "send", // hands-free, confident
    ];
    assert_eq!(kinds, expected, "{log}");
    assert!(log.contains("move closer to the bottle"), "{log}");
}

#[test]
fn confirming_a_proposal_while_did_you_say_is_open_fails_the_script() {
    let Some(_network) = isolation::private_network() else { return };
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("unanswered.toml");
    let root = workspace_root();
    let text = format!(
        "participant = \"P05\"\ninterface = \"nl\"\nscene = {:?}\n\n[[step]]\ndo = \"speak\"\nfile = {:?}\n\n\
         [[step]]\ndo = \"confirm\"\n",
        root.join("scenes/bartender.toml"),
        root.join("recordings/cmd06.wav"),
    );
    std::fs::write(&script, text).unwrap();
    let stderr = run_err(sayshape().arg("run").arg(&script).arg("--out").arg(dir.path()));
    assert!(stderr.contains("step 2 (confirm)"), "{stderr}");
}

#[test]
fn an_if_asked_answer_answers_a_question_and_passes_a_proposal_that_came_at_once() {
    let Some(_network) = isolation::private_network() else { return };
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("if_asked.toml");
    let root = workspace_root();
    let answer = "[[step]]\ndo = \"did_you_say\"\nanswer = \"confirm\"\nif_asked = true\n\n";
    let text = format!(
        "participant = \"P06\"\ninterface = \"nl\"\nscene = {:?}\n\n\
         [[step]]\ndo = \"type\"\ntext = \"stay a bit further away from the glasses\"\n\n{answer}\
         [[step]]\ndo = \"expect_target\"\nobject = \"crystal glasses\"\n\n[[step]]\ndo = \"reject\"\n\n\
         [[step]]\ndo = \"speak\"\nfile = {:?}\n\n{answer}\
         [[step]]\ndo = \"expect_target\"\nobject = \"wine bottle\"\n",
        root.join("scenes/bartender.toml"),
        root.join("recordings/cmd02.wav"),
    );
    std::fs::write(&script, text).unwrap();
    replay_script(script.to_str().unwrap(), dir.path());
    let logs = files_with_extension(dir.path(), "jsonl");
    let log = std::fs::read_to_string(&logs[0]).unwrap();
    let kinds = event_kinds(&log, &["transcript", "command", "proposal"]);
    assert_eq!(kinds, ["command", "proposal", "command", "transcript", "proposal"], "{log}");
}
