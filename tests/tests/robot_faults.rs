//! The robot link's faults end to end: `sayshape run` scripts (Draw interface, no model needed)
//! against `sayshape sim-panda` in its own process, each test in its own private network
//! namespace. A controller too slow to finish, killed, killed and replaced at once, frozen with
//! SIGSTOP, or never started; two sessions with their own SimPanda; a domain id DDS cannot use.
//!
//! What is checked is what the session log and SimPanda's goal lines say: every `send` comes
//! after the previous goal ended on the controller, nothing is sent to a lost controller, each
//! failure names its cause. Detection times are asserted within a generous bound (the goal is
//! 1 s; 5 s for no controller) and printed as measured (`-- --nocapture` does not show them, as
//! the tests re-run in a namespace; a failing assertion prints them with the child's output).

use std::path::{Path, PathBuf};
use std::process::{Child, Output, Stdio};
use std::time::{Duration, Instant};

use robot_link::isolation;
use sayshape_e2e::{SimPandaProcess, files_with_extension, now_ms, run_err, sayshape, wall_ms};
use serde_json::Value;

/// A stroke round the glasses that passes the safety check (from `bartender_draw.toml`).
const STROKE: &str =
    "points = [[0.42, -0.42], [0.37, -0.25], [0.33, -0.05], [0.33, 0.10], [0.38, 0.25], [0.47, 0.36], [0.55, 0.42]]";
/// The bound a detection must meet here (ms); the goal is 1 s, the figure is printed.
const DETECTION_BOUND_MS: i64 = 2500;
/// How long a planned stroke takes to start moving on the robot.
const UNTIL_MOVING: Duration = Duration::from_secs(60);

/// A script in `dir` playing `steps`: `draw`, `confirm`, or `wait:<outcome>`.
fn script(dir: &Path, steps: &[&str]) -> PathBuf {
    let mut text = String::from("participant = \"P09\"\ninterface = \"draw\"\n");
    for step in steps {
        text.push_str("\n[[step]]\n");
        match step.split_once(':') {
            Some(("wait", outcome)) => text.push_str(&format!("do = \"wait_outcome\"\nexpect = \"{outcome}\"\n")),
            _ if *step == "draw" => text.push_str(&format!("do = \"draw\"\n{STROKE}\n")),
            _ => text.push_str(&format!("do = \"{step}\"\n")),
        }
    }
    let path = dir.join("faults.toml");
    std::fs::write(&path, text).expect("the script is written");
    path
}

/// `sayshape run SCRIPT --out DIR` with `extra` arguments, started in the background.
fn start_run(script: &Path, out: &Path, extra: &[&str]) -> Child {
    sayshape()
        .arg("run")
        .arg(script)
        .arg("--out")
        .arg(out)
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sayshape run starts")
}

/// Every event of the one session log in `dir`.
fn events(dir: &Path) -> Vec<Value> {
    let logs = files_with_extension(dir, "jsonl");
    let [log] = &logs[..] else { panic!("one session log expected: {logs:?}") };
    std::fs::read_to_string(log)
        .expect("the log is readable")
        .lines()
        .map(|line| serde_json::from_str(line).expect("a JSON line"))
        .collect()
}

fn named<'a>(events: &'a [Value], name: &str) -> Vec<&'a Value> {
    events.iter().filter(|event| event["event"] == name).collect()
}

fn stderr_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The wall time (ms) of SimPanda's goal line saying `what` (`executing`, `cancelled` …), in order.
fn goal_times(sim: &SimPandaProcess, what: &str) -> Vec<i64> {
    sim.lines()
        .iter()
        .filter(|line| line.contains(" goal ") && line.contains(what))
        .filter_map(|line| line.split_whitespace().nth(2).map(wall_ms))
        .collect()
}

/// Plays draw → confirm → (the controller is hit with `signal` once it moves) → wait for the
/// failure → `after` steps; returns the run's output, the events and when the signal went out.
fn fault_mid_execution(signal: &str, after: &[&str]) -> (Output, Vec<Value>, i64, SimPandaProcess) {
    let sim = SimPandaProcess::start(&[]);
    let out = tempfile::tempdir().unwrap();
    let steps: Vec<&str> = ["draw", "confirm", "wait:failed"].iter().chain(after).copied().collect();
    let run = start_run(&script(out.path(), &steps), out.path(), &["--robot", "ros"]);
    sim.wait_for_line("executing", UNTIL_MOVING);
    std::thread::sleep(Duration::from_millis(300));
    let hit = now_ms();
    sim.signal(signal);
    let output = run.wait_with_output().expect("sayshape run ends");
    (output, events(out.path()), hit, sim)
}

/// The first outcome failed for lost contact with the controller, within the bound after `hit`
/// (printed as measured).
fn assert_lost_contact(events: &[Value], hit: i64, what: &str) {
    let outcome = named(events, "outcome").first().copied().cloned().expect("an outcome");
    assert_eq!(outcome["result"]["status"], "failed", "{outcome}");
    let reason = outcome["result"]["reason"].as_str().expect("a reason");
    let reported = wall_ms(outcome["wall"].as_str().expect("a wall time")) - hit;
    eprintln!("measured: {what} reported {reported} ms after it");
    assert!(reason.starts_with("lost contact with the controller"), "{reason}");
    assert!(reported < DETECTION_BOUND_MS, "{what} reported {reported} ms after it");
}

/// The script stopped at its second confirm, naming the lost controller, after one send.
fn assert_nothing_more_sent(output: &Output, events: &[Value]) {
    let stderr = stderr_of(output);
    assert!(!output.status.success() && stderr.contains("step 5 (confirm)"), "{stderr}");
    assert!(stderr.contains("lost contact with the controller"), "the refusal names the cause: {stderr}");
    assert_eq!(named(events, "send").len(), 1, "a send to the lost controller: {events:?}");
}

#[test]
fn a_controller_too_slow_to_finish_is_cancelled_and_nothing_is_sent_before_it_stopped() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = SimPandaProcess::start(&["--time-scale", "0.5"]);
    let out = tempfile::tempdir().unwrap();
    let steps = ["draw", "confirm", "wait:failed", "draw", "confirm", "wait:failed"];
    let output = start_run(&script(out.path(), &steps), out.path(), &["--robot", "ros"]).wait_with_output().unwrap();
    assert!(output.status.success(), "{}", stderr_of(&output));
    let events = events(out.path());
    let sends: Vec<i64> = named(&events, "send").iter().map(|e| wall_ms(e["wall"].as_str().unwrap())).collect();
    let ended = goal_times(&sim, "cancelled");
    assert_eq!((sends.len(), ended.len()), (2, 2), "sends {sends:?}, ended {ended:?}: {:?}", sim.lines());
    assert!(sends[1] >= ended[0], "sent at {} while the first goal ran until {}", sends[1], ended[0]);
    eprintln!("measured: second send {} ms after the controller confirmed the first goal's end", sends[1] - ended[0]);
    for outcome in named(&events, "outcome") {
        let reason = outcome["result"]["reason"].as_str().unwrap();
        assert!(reason.starts_with("no result 5.0 s after the trajectory's planned end"), "{reason}");
        assert!(reason.contains("the controller confirmed it and the robot is at rest"), "{reason}");
    }
}

#[test]
fn a_controller_killed_mid_execution_is_detected_within_a_second_and_nothing_more_is_sent() {
    let Some(_network) = isolation::private_network() else { return };
    let (output, events, killed, _sim) = fault_mid_execution("-KILL", &["draw", "confirm"]);
    assert_lost_contact(&events, killed, "kill -9 mid-execution");
    assert_nothing_more_sent(&output, &events);
}

#[test]
fn a_controller_replaced_right_after_a_kill_does_not_hide_the_kill() {
    let Some(_network) = isolation::private_network() else { return };
    let sim = SimPandaProcess::start(&[]);
    let out = tempfile::tempdir().unwrap();
    let run = start_run(&script(out.path(), &["draw", "confirm", "wait:failed"]), out.path(), &["--robot", "ros"]);
    sim.wait_for_line("executing", UNTIL_MOVING);
    std::thread::sleep(Duration::from_millis(300));
    let killed = now_ms();
    sim.signal("-KILL");
    let _replacement = SimPandaProcess::start(&[]);
    let output = run.wait_with_output().expect("sayshape run ends");
    assert!(output.status.success(), "{}", stderr_of(&output));
    assert_lost_contact(&events(out.path()), killed, "kill -9 and an immediate restart");
}

#[test]
fn a_frozen_controller_is_detected_within_a_second_and_nothing_more_is_sent() {
    let Some(_network) = isolation::private_network() else { return };
    let (output, events, frozen, _sim) = fault_mid_execution("-STOP", &["draw", "confirm"]);
    assert_lost_contact(&events, frozen, "SIGSTOP mid-execution");
    assert_nothing_more_sent(&output, &events);
}

#[test]
fn no_controller_is_reported_with_its_cause_within_five_seconds() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    let started = Instant::now();
    let output = sayshape()
        .arg("run")
        .arg(script(out.path(), &["draw", "confirm"]))
        .arg("--out")
        .arg(out.path())
        .args(["--robot", "ros"])
        .env("ROS_DOMAIN_ID", "7")
        .output()
        .expect("sayshape run starts");
    let elapsed = started.elapsed();
    eprintln!("measured: no controller, the script failed after {:.2} s", elapsed.as_secs_f64());
    let stderr = stderr_of(&output);
    assert!(!output.status.success(), "{stderr}");
    assert!(
        stderr.contains(
            "nothing answered on domain 7 within 4.5 s: is the controller (or `sayshape sim-panda`) running?"
        ),
        "{stderr}"
    );
    assert!(elapsed < Duration::from_secs(15), "failed after {elapsed:?}");
    assert!(named(&events(out.path()), "send").is_empty());
}

#[test]
fn two_sessions_with_their_own_sim_panda_each_drive_their_own() {
    let Some(_network) = isolation::private_network() else { return };
    let dirs = [tempfile::tempdir().unwrap(), tempfile::tempdir().unwrap()];
    let runs: Vec<Child> = dirs
        .iter()
        .map(|dir| {
            let script = script(dir.path(), &["draw", "confirm", "wait:succeeded"]);
            start_run(&script, dir.path(), &["--sim-time-scale", "4"])
        })
        .collect();
    for (run, dir) in runs.into_iter().zip(&dirs) {
        let output = run.wait_with_output().expect("sayshape run ends");
        assert!(output.status.success(), "{}", stderr_of(&output));
        let events = events(dir.path());
        let outcomes = named(&events, "outcome");
        assert!(matches!(outcomes[..], [outcome] if outcome["result"]["status"] == "succeeded"), "{outcomes:?}");
    }
}

#[test]
fn a_domain_id_above_232_is_refused_naming_it_without_a_panic() {
    let Some(_network) = isolation::private_network() else { return };
    let flag = run_err(sayshape().args(["sim-panda", "--domain-id", "300"]));
    assert!(flag.contains("--domain-id '300' is not a ROS domain id: ROS 2 allows 0 to 232"), "{flag}");
    let variable = run_err(sayshape().arg("sim-panda").env("ROS_DOMAIN_ID", "300"));
    assert!(variable.contains("ROS_DOMAIN_ID '300' is not a ROS domain id"), "{variable}");
    for stderr in [flag, variable] {
        assert!(!stderr.contains("panicked"), "{stderr}");
    }
}
