//! `sayshape run` replays the paper's bartender study against SimPanda: the study table it exports
//! and the Rerun recording it writes. Each test that starts DDS runs in its own private network
//! namespace, so no packet leaves the machine.
//!
//! The replay needs the release reshaper checkpoint (`models/reshaper`, the console's
//! `pipeline::DEFAULT_CHECKPOINT`); without it `sayshape run` stops with a clear error and the
//! replay test fails saying so.

use robot_link::isolation;
use sayshape_e2e::{assert_recording_holds, export_study_json, files_with_extension, replay_script, run_err, sayshape};

const BARTENDER_NL: &str = "recordings/scripts/bartender_nl.toml";

#[test]
fn the_bartender_script_replays_on_sim_panda_into_the_paper_table_and_a_valid_recording() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    let printed = replay_script(BARTENDER_NL, out.path());
    assert!(printed.contains("session log:") && printed.contains("recording:"), "{printed}");

    let table: serde_json::Value = serde_json::from_slice(&export_study_json(out.path())).unwrap();
    let rows = table["interfaces"].as_array().expect("an interfaces array");
    assert_eq!(rows.len(), 1, "{table}");
    let nl = &rows[0];
    assert_eq!(nl["interface"], "nl", "{table}");
    assert_eq!(nl["trials"], 3, "{table}");
    assert_eq!(nl["successes"], 3, "{table}");
    let iterations = nl["average_iterations"].as_f64().unwrap();
    assert!((iterations - 4.0 / 3.0).abs() < 1e-9, "average iterations {iterations}: {table}");
    assert_eq!(nl["success_rate_percent"], 100.0, "{table}");
    assert!(nl["average_time_s"].as_f64().unwrap() > 0.0, "{table}");
    assert_eq!(table["unmarked_trials"], 0, "{table}");
    assert_eq!(table["participants"][0]["participant"], "P01", "{table}");

    let recordings = files_with_extension(out.path(), "rrd");
    assert_eq!(recordings.len(), 1, "{recordings:?}");
    assert_recording_holds(
        &recordings[0],
        &[
            "world/table",
            "world/objects",
            "world/paths/original",
            "world/paths/proposal",
            "world/paths/executed",
            "log/commands",
            "log/transcripts",
            "log/safety",
            "log/operator",
            "log/robot",
            "log/study",
            "latency/reshape/total_ms",
        ],
    );
}

#[test]
fn a_failed_expectation_stops_the_script_naming_the_step_and_what_was_seen() {
    let Some(_network) = isolation::private_network() else { return };
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("early_expectation.toml");
    std::fs::write(
        &script,
        "participant = \"P02\"\ninterface = \"nl\"\n\n[[step]]\ndo = \"expect_target\"\nobject = \"cellphone\"\n",
    )
    .unwrap();
    let stderr = run_err(sayshape().arg("run").arg(&script).arg("--out").arg(dir.path()));
    assert!(
        stderr.contains("step 1 (expect_target): expected target 'cellphone', but no proposal is pending"),
        "{stderr}"
    );
    assert_eq!(files_with_extension(dir.path(), "jsonl").len(), 1, "the session log is still written");
}

#[test]
fn a_script_with_an_unknown_step_is_refused_naming_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let script = dir.path().join("typo.toml");
    std::fs::write(&script, "participant = \"P03\"\ninterface = \"nl\"\n\n[[step]]\ndo = \"confrim\"\n").unwrap();
    let stderr = run_err(sayshape().arg("run").arg(&script).arg("--out").arg(dir.path()));
    assert!(stderr.contains("typo.toml is not a valid script") && stderr.contains("confrim"), "{stderr}");
}
