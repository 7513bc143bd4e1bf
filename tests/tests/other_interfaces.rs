//! `sayshape run` replays the paper's bartender study with the Prog, Draw and Kinesthetic
//! interfaces against SimPanda (the kinesthetic one guides SimPanda's simulated hand and records
//! `/joint_states` over ROS 2), and the exported study table has a row per interface. Runs in its
//! own private network namespace, so no packet leaves the machine.

use robot_link::isolation;
use sayshape_e2e::{export_study_json, files_with_extension, replay_script};

/// Each committed script, its interface and the successes its three trials are marked with.
const SCRIPTS: [(&str, &str, u64); 3] = [
    ("recordings/scripts/bartender_prog.toml", "prog", 3),
    ("recordings/scripts/bartender_draw.toml", "draw", 2),
    ("recordings/scripts/bartender_kinesthetic.toml", "kinesthetic", 2),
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
    assert_eq!(files_with_extension(out.path(), "rrd").len(), 3);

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
