//! `sayshape eval --scenes DIR --commands FILE`, as a user runs it on the shipped evaluation
//! scenes (`scenes/eval/`) with a small commands file of their own.
//!
//! The run needs the release reshaper checkpoint (`models/reshaper`) and the sentence encoder in
//! the model store (`sayshape models fetch`, which `cargo xtask test` does).

use std::path::{Path, PathBuf};

use sayshape_e2e::{run_err, run_ok, sayshape};

/// Four commands: a further, a closer, a direction and one naming an object the scene lacks.
const FOUR_COMMANDS: &str = r#"
[[command]]
scene = "cafe"
text = "keep well away from the teapot"
class = "further"
target = "teapot"

[[command]]
scene = "bakery"
text = "go a bit closer to the mixer"
class = "closer"
target = "stand mixer"

[[command]]
scene = "workshop"
text = "bear left a little"
class = "left"

[[command]]
scene = "cafe"
text = "stay clear of the toaster"
class = "further"
target = "toaster"
absent = true
"#;

fn write_commands(dir: &Path, text: &str) -> PathBuf {
    let path = dir.join("commands.toml");
    std::fs::write(&path, text).unwrap();
    path
}

fn eval_args(commands: &Path) -> Vec<std::ffi::OsString> {
    let mut args: Vec<std::ffi::OsString> = ["eval", "--scenes", "scenes/eval", "--commands"].map(Into::into).into();
    args.push(commands.into());
    args
}

#[test]
fn the_scene_evaluation_prints_the_table_as_json() {
    let dir = tempfile::tempdir().unwrap();
    let commands = write_commands(dir.path(), FOUR_COMMANDS);
    let output = run_ok(sayshape().args(eval_args(&commands)).arg("--json"));
    let report: serde_json::Value = serde_json::from_slice(&output.stdout).expect("the output is JSON");

    assert_eq!(report["commands"], 4, "{report}");
    assert_eq!(report["scenes"], 3, "{report}");
    let classes: Vec<&str> = report["rows"].as_array().unwrap().iter().map(|r| r["class"].as_str().unwrap()).collect();
    assert_eq!(classes, ["closer", "further", "left", "right", "front", "back"], "{report}");
    for (class, count) in [("closer", 1), ("further", 1), ("left", 1), ("right", 0)] {
        let row = report["rows"].as_array().unwrap().iter().find(|r| r["class"] == class).unwrap();
        assert_eq!(row["count"], count, "{class}: {report}");
    }
    assert_eq!(report["total"]["count"], 3, "{report}");
    assert_eq!(report["absent"]["count"], 1, "{report}");
    for field in ["success_pct", "safety_refused_pct", "entered_disc", "endpoints_ok_pct", "accepted_pct"] {
        assert!(report["total"][field].is_number(), "total.{field}: {report}");
    }
    assert!(report["total"]["median_effect_cm"].is_number(), "{report}");
    assert_eq!(report["unknown_object_detection"]["of"], 1, "{report}");
    assert_eq!(report["false_alarms"]["of"], 3, "{report}");
    let (p50, p95) = (report["latency_ms"]["p50"].as_f64().unwrap(), report["latency_ms"]["p95"].as_f64().unwrap());
    assert!(p50 > 0.0 && p95 >= p50, "{report}");

    let results = report["results"].as_array().unwrap();
    assert_eq!(results.len(), 4, "{report}");
    assert_eq!(results[0]["scene"], "cafe");
    assert_eq!(results[2]["class"], "left");
    assert!(results[0]["verdict"]["effect_m"].is_number(), "{report}");
    assert!(results[3]["verdict"].is_null() && results[3]["absent"] == true, "{report}");
    for result in results {
        assert!(result["safe"].is_boolean() && result["flagged_unknown"].is_boolean(), "{result}");
        // The pipeline pins start and goal to the original's.
        assert_eq!(result["endpoints_ok"], true, "{result}");
    }
}

#[test]
fn an_unknown_class_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = FOUR_COMMANDS.replacen("class = \"left\"", "class = \"sideways\"", 1);
    let stderr = run_err(sayshape().args(eval_args(&write_commands(dir.path(), &text))));
    assert!(stderr.contains("unknown class 'sideways'") && stderr.contains("command 3"), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
}

#[test]
fn an_unknown_scene_is_refused_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let text = FOUR_COMMANDS.replacen("scene = \"bakery\"", "scene = \"atlantis\"", 1);
    let stderr = run_err(sayshape().args(eval_args(&write_commands(dir.path(), &text))));
    assert!(stderr.contains("unknown scene 'atlantis'") && stderr.contains("atlantis.toml"), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
}

#[test]
fn a_missing_commands_file_is_named() {
    let stderr = run_err(sayshape().args(["eval", "--scenes", "scenes/eval", "--commands", "no/such/commands.toml"]));
    assert!(stderr.contains("no/such/commands.toml"), "{stderr}");
    assert_eq!(stderr.trim().lines().count(), 1, "{stderr}");
}
