//! The study coordinator's workflow end to end: `study plan` writes a counterbalanced plan for 4
//! participants on 4 interfaces; a headless script per participant and block, generated from the
//! plan in that participant's order, runs the block's two trials against SimPanda (trial 1: one
//! proposal, confirmed, a success; trial 2: two proposals, both rejected, a failure) and answers
//! the plan's questionnaire with known ratings; then `study export` (csv, per-trial csv, json,
//! md) and `study plot` are checked against what the scripts did. Runs in its own private
//! network namespace.

use std::path::Path;

use robot_link::isolation;
use sayshape_e2e::{files_with_extension, run_err, run_ok, sayshape, workspace_root};

const INTERFACES: [&str; 4] = ["nl", "prog", "draw", "kinesthetic"];
const ITEMS: [&str; 5] = ["satisfied", "easy", "safe", "natural", "predictable"];

/// The step that makes one proposal on `interface`: a path round the glasses that is safe.
fn propose(interface: &str) -> &'static str {
    match interface {
        "nl" => "do = \"type\"\ntext = \"stay a bit further away from the glasses\"",
        "prog" => "do = \"set_weights\"\ntarget = \"crystal glasses\"\ndistance = 1.5",
        "draw" => {
            "do = \"draw\"\npoints = [[0.42, -0.42], [0.37, -0.25], [0.33, -0.05], [0.33, 0.10], [0.38, 0.25], \
             [0.47, 0.36], [0.55, 0.42]]"
        }
        _ => {
            "do = \"guide\"\npoints = [[0.42, -0.42, 0.20], [0.37, -0.25, 0.22], [0.33, -0.05, 0.24], \
             [0.33, 0.10, 0.24], [0.38, 0.25, 0.22], [0.47, 0.36, 0.21], [0.55, 0.42, 0.20]]"
        }
    }
}

/// The rating participant `p` (from 0) gives item `j` on the interface at `k` of [`INTERFACES`].
fn rating(p: usize, k: usize, j: usize) -> u8 {
    1 + ((p + k + j) % 5) as u8
}

/// The script of participant `p`'s block on `interface`, answering the questionnaire of `plan`.
fn block_script(participant: &str, p: usize, interface: &str, plan: &Path) -> String {
    let k = INTERFACES.iter().position(|i| *i == interface).unwrap();
    let steps = [
        propose(interface),
        "do = \"expect_safety\"\nresult = \"ok\"",
        "do = \"confirm\"",
        "do = \"wait_outcome\"",
        "do = \"mark\"\nresult = \"success\"",
        propose(interface),
        "do = \"reject\"",
        propose(interface),
        "do = \"reject\"",
        "do = \"mark\"\nresult = \"failure\"",
    ];
    let answers: Vec<String> =
        ITEMS.iter().enumerate().map(|(j, item)| format!("{item} = {}", rating(p, k, j))).collect();
    let mut script = format!(
        "participant = \"{participant}\"\ninterface = \"{interface}\"\nscene = \"{}\"\nstudy = \"{}\"\n",
        workspace_root().join("scenes/bartender.toml").display(),
        plan.display()
    );
    for step in steps {
        script.push_str(&format!("\n[[step]]\n{step}\n"));
    }
    script.push_str(&format!("\n[[step]]\ndo = \"rate\"\nanswers = {{ {} }}\n", answers.join(", ")));
    script
}

/// Each participant's id and interface order, as the plan file gives them.
fn plan_orders(plan: &Path) -> Vec<(String, Vec<String>)> {
    let plan: toml::Value = toml::from_str(&std::fs::read_to_string(plan).unwrap()).unwrap();
    assert_eq!(plan["trials"].as_integer(), Some(2));
    let participants = plan["participant"].as_array().unwrap();
    participants
        .iter()
        .map(|participant| {
            let order = participant["order"].as_array().unwrap().iter().map(|i| i.as_str().unwrap().to_owned());
            (participant["id"].as_str().unwrap().to_owned(), order.collect())
        })
        .collect()
}

fn export(sessions: &Path, plan: &Path, args: &[&str]) -> (String, String) {
    let output =
        run_ok(sayshape().args(["study", "export", "--sessions"]).arg(sessions).arg("--plan").arg(plan).args(args));
    (String::from_utf8(output.stdout).unwrap(), String::from_utf8(output.stderr).unwrap())
}

#[test]
fn a_planned_study_runs_headless_and_its_export_and_figures_match_the_scripts() {
    let Some(_network) = isolation::private_network() else { return };
    let dir = tempfile::tempdir().unwrap();
    let (plan, sessions, figures) = (dir.path().join("plan.toml"), dir.path().join("sessions"), dir.path().join("fig"));
    run_ok(sayshape().args(["study", "plan", "--participants", "4", "--trials", "2", "--out"]).arg(&plan));
    let orders = plan_orders(&plan);
    assert_eq!(orders.len(), 4);
    for position in 0..4 {
        let firsts: std::collections::BTreeSet<&str> = orders.iter().map(|(_, o)| o[position].as_str()).collect();
        assert_eq!(firsts.len(), 4, "each interface once in position {position}: {orders:?}");
    }
    let error = run_err(sayshape().args(["console", "--participant", "P09", "--plan"]).arg(&plan));
    assert!(error.contains("'P09' is not in the plan (it has P01 … P04)"), "{error}");

    for (p, (participant, order)) in orders.iter().enumerate() {
        for interface in order {
            let script = dir.path().join(format!("{participant}_{interface}.toml"));
            std::fs::write(&script, block_script(participant, p, interface, &plan)).unwrap();
            run_ok(sayshape().arg("run").arg(&script).args(["--sim-time-scale", "4", "--out"]).arg(&sessions));
        }
    }
    assert_eq!(files_with_extension(&sessions, "jsonl").len(), 16);

    let (json, warnings) = export(&sessions, &plan, &["--format", "json"]);
    assert!(!warnings.contains("marked trials"), "no planned block is missing: {warnings}");
    let table: serde_json::Value = serde_json::from_str(&json).unwrap();
    for interface in INTERFACES {
        let row = table["interfaces"].as_array().unwrap().iter().find(|row| row["interface"] == interface).unwrap();
        assert_eq!((row["trials"].as_u64(), row["successes"].as_u64()), (Some(8), Some(4)), "{interface}: {row}");
        assert_eq!(row["average_iterations"], 1.5, "{interface}");
        assert_eq!(row["iterations"]["n"], 4, "spread across the 4 participants");
        assert_eq!(
            (row["iterations"]["sd"].as_f64(), row["success_percent"]["mean"].as_f64()),
            (Some(0.0), Some(50.0))
        );
        assert!(row["time_s"]["ci95_low"].as_f64().unwrap() <= row["time_s"]["ci95_high"].as_f64().unwrap());
    }
    let ratings = table["ratings"].as_array().unwrap();
    assert_eq!(ratings.len(), 20, "five items on four interfaces");
    for row in ratings {
        let k = INTERFACES.iter().position(|i| row["interface"] == *i).unwrap();
        let j = ITEMS.iter().position(|item| row["item"] == *item).unwrap();
        let mean = (0..4).map(|p| f64::from(rating(p, k, j))).sum::<f64>() / 4.0;
        assert!((row["score"]["mean"].as_f64().unwrap() - mean).abs() < 1e-12, "{row}");
        assert!((row["score_100"]["mean"].as_f64().unwrap() - (mean - 1.0) * 25.0).abs() < 1e-9, "{row}");
    }

    let (trials, _) = export(&sessions, &plan, &["--format", "csv", "--per-trial"]);
    let rows: Vec<&str> = trials.lines().collect();
    assert_eq!(
        rows[0],
        "participant,interface,trial,iterations,time_s,success,satisfied,easy,safe,natural,predictable"
    );
    assert_eq!(rows.len(), 33, "{trials}");
    let p03_draw: Vec<&str> = rows.iter().copied().filter(|row| row.starts_with("P03,draw,")).collect();
    let ratings_of_p03_draw: Vec<String> = (0..5).map(|j| rating(2, 2, j).to_string()).collect();
    for (row, (trial, iterations, success)) in p03_draw.iter().zip([(1, 1, 1), (2, 2, 0)]) {
        let fields: Vec<&str> = row.split(',').collect();
        assert_eq!(
            (fields[2], fields[3], fields[5]),
            (&*trial.to_string(), &*iterations.to_string(), &*success.to_string())
        );
        assert_eq!(fields[6..], ratings_of_p03_draw.iter().map(String::as_str).collect::<Vec<_>>()[..], "{row}");
    }
    let (csv, _) = export(&sessions, &plan, &["--format", "csv"]);
    assert!(csv.lines().next().unwrap().ends_with("predictable_ci95_high,predictable_100"), "{csv}");
    let (md, _) = export(&sessions, &plan, &["--format", "md"]);
    assert!(md.contains("16 session logs, 32 marked trials.") && md.contains("## Ratings"), "{md}");
    assert!(!md.contains("Planned blocks missing"), "{md}");

    let plotted = run_ok(sayshape().args(["study", "plot", "--sessions"]).arg(&sessions).arg("--out").arg(&figures));
    let written = String::from_utf8(plotted.stdout).unwrap();
    assert_eq!(written.lines().count(), 18, "{written}");
    for name in ["iterations", "time", "success", "rating_natural", "time_per_trial"] {
        for extension in ["png", "svg"] {
            assert!(
                figures.join(format!("{name}.{extension}")).metadata().unwrap().len() > 1_000,
                "{name}.{extension}"
            );
        }
    }

    let p04_last = orders[3].1.last().unwrap();
    let dropped = files_with_extension(&sessions, "jsonl")
        .into_iter()
        .find(|path| path.file_name().unwrap().to_string_lossy().starts_with(&format!("P04_{p04_last}_")))
        .unwrap();
    std::fs::remove_file(dropped).unwrap();
    let (md, warnings) = export(&sessions, &plan, &["--format", "md"]);
    assert!(warnings.contains(&format!("P04 block 4 ({p04_last}) has 0 of 2 marked trials")), "{warnings}");
    assert!(md.contains("## Planned blocks missing"), "{md}");
}
