//! Height and speed commands through the real binary: `sayshape reshape --json` reports the 3-D
//! path and both speed profiles, and a scripted session lifts the path over the glasses, slows
//! it down near them on the lifted path and executes both on the simulated Panda (DDS: a private
//! network namespace).

use robot_link::isolation;
use sayshape_e2e::{event_kinds, files_with_extension, replay_script, run_ok, sayshape};
use serde_json::Value;

const SCRIPT: &str = "recordings/scripts/bartender_heights_speed.toml";

fn reshape_json(command: &str) -> Value {
    let output = run_ok(sayshape().args(["reshape", "--json", "--command", command]));
    serde_json::from_slice(&output.stdout).expect("reshape --json prints JSON")
}

fn numbers(value: &Value) -> Vec<f64> {
    value.as_array().expect("an array").iter().map(|v| v.as_f64().expect("a number")).collect()
}

fn heights(path: &Value) -> Vec<f64> {
    path.as_array().expect("waypoints").iter().map(|p| p[2].as_f64().expect("z")).collect()
}

#[test]
fn higher_over_the_glasses_lifts_the_path_there_and_keeps_the_speed() {
    let json = reshape_json("go a bit higher over the crystal glasses");
    assert_eq!(json["motion"]["class"], "higher", "{json}");
    assert_eq!(json["motion"]["target"], "crystal glasses", "{json}");
    assert_eq!(json["sendable"], true, "{json}");
    let (before, after) = (heights(&json["original"]), heights(&json["reshaped"]));
    let top = |z: &[f64]| z.iter().copied().fold(f64::MIN, f64::max);
    assert!(top(&after) - top(&before) > 0.02, "{before:?} -> {after:?}");
    assert_eq!(json["original"][0], json["reshaped"][0]);
    let speed = numbers(&json["reshaped_speed"]);
    assert_eq!(speed.len(), after.len());
    assert!(speed.iter().all(|&s| s == 1.0), "{speed:?}");
    assert!(json["notes"][0].as_str().is_some_and(|n| n.contains("higher over the crystal glasses")), "{json}");
}

#[test]
fn slower_near_the_glasses_slows_only_there() {
    let json = reshape_json("slow down near the crystal glasses");
    assert_eq!(json["motion"]["class"], "slower", "{json}");
    assert_eq!(json["sendable"], true, "{json}");
    let speed = numbers(&json["reshaped_speed"]);
    let (slowest, fastest) = speed.iter().fold((f64::MAX, f64::MIN), |(lo, hi), &s| (lo.min(s), hi.max(s)));
    assert!(slowest < 0.7 && fastest > 0.99, "{speed:?}");
    assert_eq!(numbers(&json["original_speed"]).len(), json["original"].as_array().unwrap().len());
    assert_eq!(json["original"].as_array().unwrap()[0], json["reshaped"].as_array().unwrap()[0]);
}

#[test]
fn a_script_lifts_then_slows_the_path_and_the_robot_runs_both() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    replay_script(SCRIPT, out.path());
    let logs = files_with_extension(out.path(), "jsonl");
    let log = std::fs::read_to_string(&logs[0]).unwrap();
    let kinds = event_kinds(&log, &["proposal", "confirm", "send", "outcome"]);
    assert_eq!(kinds, ["proposal", "confirm", "send", "outcome", "proposal", "confirm", "send", "outcome"], "{log}");
    let proposals: Vec<Value> = log
        .lines()
        .map(|line| serde_json::from_str::<Value>(line).unwrap())
        .filter(|event| event["event"] == "proposal")
        .collect();
    assert!(proposals[0]["speed"].is_null(), "a height command keeps the default speed: {}", proposals[0]);
    assert_eq!(proposals[1]["original"], proposals[0]["reshaped"], "the slower command starts from the lifted path");
    let speed = numbers(&proposals[1]["speed"]);
    assert!(speed.iter().any(|&s| s < 0.7), "{speed:?}");
}
