//! `sayshape study export` on committed session logs of the bartender study.
//!
//! `tests/fixtures/sessions/bartender/` holds three sessions with hand-computed answers:
//! - P01 on NL: trial 1 accepted at the 1st proposal, marked a success at 78.4 s; trial 2 rejects
//!   an unsafe proposal and accepts the 2nd, a success after 84 s;
//! - P02 on NL, spoken: accepted at the 1st proposal, a success at 81 s; then the log's last line
//!   is cut off (a crash) and trial 2 is unmarked;
//! - P01 on Draw: an unsafe drawing, then a 2nd that is accepted but fails on the robot; marked a
//!   failure at 120 s.

use sayshape_e2e::{fixture, run_err, run_ok, sayshape};

fn export(format: &str) -> (String, String) {
    let output = run_ok(
        sayshape().args(["study", "export", "--format", format, "--sessions"]).arg(fixture("sessions/bartender")),
    );
    (String::from_utf8(output.stdout).unwrap(), String::from_utf8(output.stderr).unwrap())
}

#[test]
fn csv_export_gives_the_papers_statistics_per_interface_and_participant() {
    let (csv, _) = export("csv");
    let means: Vec<String> = csv.lines().map(|line| line.split(',').take(8).collect::<Vec<_>>().join(",")).collect();
    assert_eq!(
        means.join("\n"),
        "scope,participant,interface,trials,successes,average_iterations,success_rate_percent,average_time_s\n\
         interface,,nl,3,3,1.3333333333333333,100,81.13333333333334\n\
         interface,,draw,1,0,2,0,120\n\
         participant,P01,nl,2,2,1.5,100,81.2\n\
         participant,P01,draw,1,0,2,0,120\n\
         participant,P02,nl,1,1,1,100,81\n\
         unmarked,P02,nl,1,,,,"
    );
}

#[test]
fn csv_export_spreads_each_interface_across_participants() {
    let (csv, _) = export("csv");
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let nl: Vec<&str> = csv.lines().nth(1).unwrap().split(',').collect();
    let column = |name: &str| nl[header.iter().position(|field| *field == name).unwrap()].parse::<f64>().unwrap();
    // P01 averaged 1.5 iterations on NL, P02 1: SD 0.354, median 1.25.
    assert!((column("iterations_sd") - 0.5 / 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(column("iterations_median"), 1.25);
    assert!((column("iterations_ci95_high") - (1.25 + 12.706 * 0.25)).abs() < 1e-9);
}

#[test]
fn per_trial_csv_has_one_row_per_marked_trial() {
    let output = run_ok(
        sayshape()
            .args(["study", "export", "--format", "csv", "--per-trial", "--sessions"])
            .arg(fixture("sessions/bartender")),
    );
    let csv = String::from_utf8(output.stdout).unwrap();
    let rows: Vec<&str> = csv.lines().collect();
    assert_eq!(rows[0], "participant,interface,trial,iterations,time_s,success");
    assert_eq!(rows.len(), 5, "four marked trials: {csv}");
    assert!(rows.contains(&"P01,draw,1,2,120,0"), "{csv}");
}

#[test]
fn a_log_cut_off_by_a_crash_is_counted_and_its_last_line_reported() {
    let (_, stderr) = export("csv");
    assert!(stderr.contains("P02_nl_20260504T100000Z.jsonl: line 12 is cut off"), "{stderr}");
}

#[test]
fn markdown_export_is_the_papers_table_with_definitions() {
    let (md, _) = export("md");
    assert!(md.contains("3 session logs, 4 marked trials (1 unmarked trial not counted)."), "{md}");
    assert!(md.contains("| Interface | Trials | Avg. iterations | Success rate % | Avg. time (s) |"), "{md}");
    assert!(md.contains("| NL | 3 | 1.33 | 100.00 | 81.1 |"), "{md}");
    assert!(md.contains("| Draw | 1 | 2.00 | 0.00 | 120.0 |"), "{md}");
    assert!(md.contains("| P01 | NL | 2 | 1.50 | 100.00 | 81.2 |"), "{md}");
    assert!(md.contains("[^definitions]: A trial is"), "{md}");
}

#[test]
fn json_export_holds_both_tables() {
    let (json, _) = export("json");
    let table: serde_json::Value = serde_json::from_str(&json).unwrap();
    assert_eq!(table["sessions"], 3);
    assert_eq!(table["unmarked_trials"], 1);
    assert_eq!(table["interfaces"][0]["interface"], "nl");
    assert_eq!(table["interfaces"][0]["successes"], 3);
    assert_eq!(table["interfaces"][1]["average_iterations"], 2.0);
    assert_eq!(table["participants"].as_array().unwrap().len(), 3);
}

#[test]
fn out_writes_the_export_to_a_file_instead_of_stdout() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("study.csv");
    let output = run_ok(
        sayshape()
            .args(["study", "export", "--format", "csv", "--sessions"])
            .arg(fixture("sessions/bartender"))
            .arg("--out")
            .arg(&out),
    );
    assert!(output.stdout.is_empty());
    assert!(std::fs::read_to_string(&out).unwrap().starts_with("scope,participant,interface,"));
}

#[test]
fn a_garbled_log_fails_the_export_naming_file_and_line() {
    let stderr =
        run_err(sayshape().args(["study", "export", "--format", "md", "--sessions"]).arg(fixture("sessions/garbled")));
    assert!(stderr.contains("P03_prog_20260504T120000Z.jsonl, line 4: not a session record"), "{stderr}");
    assert_eq!(stderr.lines().count(), 1, "{stderr}");
}

#[test]
fn skip_invalid_leaves_out_the_garbled_line_names_it_and_counts_the_rest_of_the_log() {
    let output = run_ok(
        sayshape()
            .args(["study", "export", "--format", "csv", "--skip-invalid", "--sessions"])
            .arg(fixture("sessions/garbled")),
    );
    let stderr = String::from_utf8(output.stderr).unwrap();
    assert!(
        stderr.contains("P03_prog_20260504T120000Z.jsonl: skipped 1 invalid line(s), the first line 4"),
        "{stderr}"
    );
    let csv = String::from_utf8(output.stdout).unwrap();
    assert!(csv.contains("interface,,draw,1,0,2,0,120") && csv.contains("participant,P03,prog,1,0,2,0,120"), "{csv}");
}

#[test]
fn a_directory_without_session_logs_is_an_error_naming_it() {
    let dir = tempfile::tempdir().unwrap();
    let stderr = run_err(sayshape().args(["study", "export", "--format", "csv", "--sessions"]).arg(dir.path()));
    assert!(
        stderr.contains("no session logs (*.jsonl) in") && stderr.contains(&dir.path().display().to_string()),
        "{stderr}"
    );
}

#[test]
fn a_missing_directory_is_an_error_naming_it() {
    let stderr =
        run_err(sayshape().args(["study", "export", "--format", "csv", "--sessions", "/nonexistent/sessions"]));
    assert!(stderr.contains("cannot list session logs in /nonexistent/sessions"), "{stderr}");
}

#[test]
fn an_unknown_format_is_refused_with_the_choices() {
    let stderr = run_err(sayshape().args(["study", "export", "--format", "xlsx", "--sessions", "."]));
    assert!(stderr.contains("xlsx") && stderr.contains("csv") && stderr.contains("md"), "{stderr}");
}
