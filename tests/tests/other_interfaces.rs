//! `sayshape run` replays the paper's bartender study with the Prog, Draw and Kinesthetic
//! interfaces against SimPanda (the kinesthetic one guides SimPanda's simulated hand and records
//! `/joint_states` over ROS 2), and the exported study table has a row per interface. Runs in its
//! own private network namespace, so no packet leaves the machine. Each session's Rerun recording
//! passes the stock CLI's `rerun rrd verify` and holds the scene, the paths and the logs.

use robot_link::isolation;
use sayshape_e2e::{assert_recording_holds, export_study_json, files_with_extension, replay_script};

/// Each committed script, its interface and the successes its three trials are marked with.
const SCRIPTS: [(&str, &str, u64); 3] = [
    ("recordings/scripts/bartender_prog.toml", "prog", 3),
    ("recordings/scripts/bartender_draw.toml", "draw", 2),
    ("recordings/scripts/bartender_kinesthetic.toml", "kinesthetic", 2),
];

/// What every interface's recording holds: the scene, the original, each proposal, what the robot
/// executed, the safety verdicts, the operator's answers, the robot's outcomes and the trial marks.
const RECORDED_ENTITIES: [&str; 10] = [
    "world/table",
    "world/objects",
    "world/paths/original",
    "world/paths/proposal",
    "world/paths/executed",
    "log/safety",
    "log/operator",
    "log/robot",
    "log/study",
    "latency/execution_s",
];

#[test]
fn the_prog_draw_and_kinesthetic_scripts_replay_on_sim_panda_into_one_row_per_interface() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    for (script, _, _) in SCRIPTS {
        let printed = replay_script(script, out.path());
        assert!(printed.contains("session log:"), "{script}: {printed}");
    }
    assert_eq!(files_with_extension(out.path(), "jsonl").len(), 3);
    let recordings = files_with_extension(out.path(), "rrd");
    assert_eq!(recordings.len(), 3, "{recordings:?}");
    for (_, interface, _) in SCRIPTS {
        let recording = recordings
            .iter()
            .find(|path| {
                path.file_name().is_some_and(|name| name.to_string_lossy().contains(&format!("_{interface}_")))
            })
            .unwrap_or_else(|| panic!("no {interface} recording among {recordings:?}"));
        assert_recording_holds(recording, &RECORDED_ENTITIES);
    }

    let table: serde_json::Value = serde_json::from_slice(&export_study_json(out.path())).unwrap();
    let rows = table["interfaces"].as_array().expect("an interfaces array");
    assert_eq!(rows.len(), 3, "{table}");
    for (_, interface, successes) in SCRIPTS {
        let row = rows
            .iter()
            .find(|row| row["interface"] == interface)
            .unwrap_or_else(|| panic!("no {interface} row: {table}"));
        assert_eq!(row["trials"], 3, "{interface}: {table}");
        assert_eq!(row["successes"], successes, "{interface}: {table}");
        assert!(row["average_iterations"].as_f64().unwrap() >= 1.0, "{interface}: {table}");
        assert!(row["average_time_s"].as_f64().unwrap() > 0.0, "{interface}: {table}");
    }
    assert_eq!(table["unmarked_trials"], 0, "{table}");
}
