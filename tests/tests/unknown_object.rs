//! A command about an object the scene does not have, driven through the real binary: the
//! proposal says so and cannot be sent until the operator picks the object; `sayshape reshape`
//! reports it in its JSON. The script test starts DDS, so it runs in a private network namespace.

use robot_link::isolation;
use sayshape_e2e::{event_kinds, files_with_extension, replay_script, run_err, run_ok, sayshape};

const SCRIPT: &str = "recordings/scripts/bartender_unknown_object.toml";

fn reshape_json(args: &[&str]) -> serde_json::Value {
    let output = run_ok(sayshape().args(["reshape", "--json"]).args(args));
    serde_json::from_slice(&output.stdout).expect("reshape --json prints JSON")
}

#[test]
fn reshape_json_names_the_missing_object_and_is_not_sendable_until_a_target_is_given() {
    let missing = reshape_json(&["--command", "keep away from the kettle"]);
    assert_eq!(missing["unknown_target"]["named"], "kettle", "{missing}");
    assert_eq!(missing["sendable"], false, "{missing}");
    let picked = reshape_json(&["--command", "keep away from the kettle", "--target", "wine bottle"]);
    assert!(picked["unknown_target"].is_null(), "{picked}");
    assert_eq!(picked["target"]["label"], "wine bottle", "{picked}");
    let direction = reshape_json(&["--command", "move to the left"]);
    assert_eq!(direction["names_object"], false, "{direction}");
    assert!(direction["unknown_target"].is_null(), "a direction command names no object: {direction}");
    let error = run_err(sayshape().args(["reshape", "--command", "avoid it", "--target", "kettle"]));
    assert!(error.contains("no object 'kettle'") && error.contains("wine bottle"), "{error}");
}

#[test]
fn a_script_picks_the_object_the_command_meant_and_only_then_sends() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    replay_script(SCRIPT, out.path());
    let logs = files_with_extension(out.path(), "jsonl");
    let log = std::fs::read_to_string(&logs[0]).unwrap();
    let kinds = event_kinds(&log, &["proposal", "target_picked", "confirm", "send"]);
    assert_eq!(kinds, ["proposal", "target_picked", "proposal", "confirm", "send"], "{log}");
    assert!(log.contains("no 'kettle' in this scene"), "{log}");
}

#[test]
fn confirming_a_proposal_about_a_missing_object_fails_the_script() {
    let Some(_network) = isolation::private_network() else { return };
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("no_pick.toml");
    let scene = sayshape_e2e::workspace_root().join("scenes/bartender.toml");
    let text = format!(
        "participant = \"P05\"\ninterface = \"nl\"\nscene = {scene:?}\n\n[[step]]\ndo = \"type\"\n\
         text = \"keep away from the kettle\"\n\n[[step]]\ndo = \"confirm\"\n"
    );
    std::fs::write(&script, text).unwrap();
    let stderr = run_err(sayshape().arg("run").arg(&script).arg("--out").arg(dir.path()));
    assert!(stderr.contains("step 2 (confirm)") && stderr.contains("pick one"), "{stderr}");
}

#[test]
fn a_name_of_a_label_s_kind_names_it_and_a_shared_modifier_alone_does_not() {
    let tea_table = sayshape_e2e::workspace_root().join("scenes/eval/tea_table.toml");
    let cafe = sayshape_e2e::workspace_root().join("scenes/eval/cafe.toml");
    for command in ["keep well clear of the tea tin", "slow down near the tea tin"] {
        let by_kind = reshape_json(&["--scene", tea_table.to_str().unwrap(), "--command", command]);
        assert!(by_kind["unknown_target"].is_null(), "{command}: {by_kind}");
        assert_eq!(by_kind["target"]["label"], "tea caddy", "{command}: {by_kind}");
    }
    let tamper = reshape_json(&["--scene", cafe.to_str().unwrap(), "--command", "skim closer to the coffee tamper"]);
    assert_eq!(tamper["unknown_target"]["named"], "coffee tamper", "{tamper}");
    assert_eq!(tamper["unknown_target"]["shared_word"], "coffee", "{tamper}");
    assert_eq!(tamper["sendable"], false, "{tamper}");
}
