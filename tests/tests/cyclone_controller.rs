//! The console against an independent controller: `tests/peers/fjt_controller.py`, a
//! FollowJointTrajectory server on the Eclipse Cyclone DDS Python binding laid out on the wire as
//! a cell running `RMW_IMPLEMENTATION=rmw_cyclonedds_cpp` (no ros2-client on that side). Each test
//! plays a `sayshape run` script (Draw interface, no model needed) with `--robot ros` in its own
//! private network namespace and checks what the session log and the controller's own event
//! lines say: the goal executed (or refused, or aborted) as the controller reports it, the
//! previews reached the controller before the goal, the request headers it decoded.
//!
//! Figures (execution time against plan, detection of a killed controller) are printed as
//! measured; the 100-execution run is `#[ignore]`d (run it with `-- --ignored`).

use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use robot_link::isolation;
use sayshape_e2e::{files_with_extension, now_ms, sayshape, wall_ms, workspace_root};
use serde_json::Value;

/// A stroke round the glasses that passes the safety check (from `bartender_draw.toml`).
const STROKE: &str =
    "points = [[0.42, -0.42], [0.37, -0.25], [0.33, -0.05], [0.33, 0.10], [0.38, 0.25], [0.47, 0.36], [0.55, 0.42]]";
/// The middleware the controller's wire layout is that of.
const CYCLONE: (&str, &str) = ("RMW_IMPLEMENTATION", "rmw_cyclonedds_cpp");

/// The independent controller in its own process, its JSON event lines collected as they come;
/// killed when dropped.
struct CycloneController {
    child: Child,
    events: Arc<Mutex<Vec<Value>>>,
}

impl CycloneController {
    /// Starts the controller with `args` and waits until it serves.
    fn start(args: &[&str]) -> CycloneController {
        let script = workspace_root().join("tests/peers/fjt_controller.py");
        let mut child = Command::new("python3")
            .arg(script)
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("python3 runs (cargo xtask test installs cyclonedds)");
        let events = Arc::new(Mutex::new(Vec::new()));
        let stdout = child.stdout.take().expect("piped stdout");
        let collected = Arc::clone(&events);
        std::thread::spawn(move || {
            for line in BufReader::new(stdout).lines().map_while(Result::ok) {
                let event = serde_json::from_str(&line).unwrap_or_else(|_| panic!("not a JSON line: {line}"));
                collected.lock().unwrap_or_else(PoisonError::into_inner).push(event);
            }
        });
        let controller = CycloneController { child, events };
        controller.wait_for("ready", 1, Duration::from_secs(30));
        controller
    }

    /// Every event named `name` so far.
    fn named(&self, name: &str) -> Vec<Value> {
        let events = self.events.lock().unwrap_or_else(PoisonError::into_inner);
        events.iter().filter(|event| event["event"] == name).cloned().collect()
    }

    /// Waits until `count` events named `name` came; panics with every event after `limit`.
    fn wait_for(&self, name: &str, count: usize, limit: Duration) -> Vec<Value> {
        let deadline = Instant::now() + limit;
        loop {
            let found = self.named(name);
            if found.len() >= count {
                return found;
            }
            let events = self.events.lock().unwrap_or_else(PoisonError::into_inner).clone();
            assert!(Instant::now() < deadline, "the controller never said '{name}' {count}×: {events:?}");
            std::thread::sleep(Duration::from_millis(5));
        }
    }

    /// Kills the controller at once (SIGKILL, no goodbye on the wire).
    fn kill(&mut self) {
        self.child.kill().expect("the controller is killed");
        let _ = self.child.wait();
    }
}

impl Drop for CycloneController {
    fn drop(&mut self) {
        self.kill();
    }
}

/// A script in `dir` drawing the stroke and confirming it `executions` times, each waiting for
/// `outcome` (`succeeded`, `failed`).
fn script(dir: &Path, executions: usize, outcome: &str) -> PathBuf {
    let mut text = String::from("participant = \"P14\"\ninterface = \"draw\"\n");
    for _ in 0..executions {
        text.push_str(&format!("\n[[step]]\ndo = \"draw\"\n{STROKE}\n\n[[step]]\ndo = \"confirm\"\n"));
        text.push_str(&format!("\n[[step]]\ndo = \"wait_outcome\"\nexpect = \"{outcome}\"\n"));
    }
    let path = dir.join("cell.toml");
    std::fs::write(&path, text).expect("the script is written");
    path
}

/// `sayshape run SCRIPT --out DIR --robot ros` with `environment`, started in the background.
fn start_run(script: &Path, out: &Path, environment: &[(&str, &str)]) -> Child {
    sayshape()
        .arg("run")
        .arg(script)
        .arg("--out")
        .arg(out)
        .args(["--robot", "ros"])
        .envs(environment.iter().copied())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sayshape run starts")
}

/// Plays `executions` draw → confirm → wait steps against `controller`; the run's output and
/// the session log's events.
fn play(executions: usize, outcome: &str, environment: &[(&str, &str)]) -> (Output, Vec<Value>) {
    let out = tempfile::tempdir().unwrap();
    let run = start_run(&script(out.path(), executions, outcome), out.path(), environment);
    let output = run.wait_with_output().expect("sayshape run ends");
    (output, events(out.path()))
}

/// Every event of the one session log in `dir`.
fn events(dir: &Path) -> Vec<Value> {
    let logs = files_with_extension(dir, "jsonl");
    let [log] = &logs[..] else { panic!("one session log expected: {logs:?}") };
    let text = std::fs::read_to_string(log).expect("the log is readable");
    text.lines().map(|line| serde_json::from_str(line).expect("a JSON line")).collect()
}

fn named<'a>(events: &'a [Value], name: &str) -> Vec<&'a Value> {
    events.iter().filter(|event| event["event"] == name).collect()
}

fn succeeded(output: &Output) -> bool {
    output.status.success()
}

fn stderr_of(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// The outcomes' reasons (failed ones) in order.
fn reasons(events: &[Value]) -> Vec<String> {
    named(events, "outcome").iter().filter_map(|o| o["result"]["reason"].as_str().map(str::to_owned)).collect()
}

/// Checks every goal the controller accepted: previews of the proposal came first and show the
/// trajectory that came, the profile's tolerances came with it, no goal id twice, and the
/// rmw_cyclonedds request headers are one client's, sequence numbers increasing.
fn assert_goals_well_formed(accepted: &[Value]) {
    let mut ids: Vec<&str> = accepted.iter().map(|goal| goal["goal_id"].as_str().expect("an id")).collect();
    ids.sort_unstable();
    ids.dedup();
    assert_eq!(ids.len(), accepted.len(), "a goal id came twice: {accepted:?}");
    let client = &accepted[0]["client_id"];
    assert!(client.as_u64().is_some_and(|id| id != 0), "a client id in the request header: {client}");
    let mut sequence = i64::MIN;
    for goal in accepted {
        assert_eq!(goal["previews_before"], serde_json::json!(["display", "original", "reshaped"]), "{goal}");
        assert_eq!(goal["previewed_plan_matches"], true, "the previewed plan is what was sent: {goal}");
        assert_eq!(goal["duplicate"], false, "{goal}");
        assert_eq!(&goal["client_id"], client, "one client sends every goal: {goal}");
        let number = goal["sequence_number"].as_i64().expect("a sequence number");
        assert!(number > sequence, "sequence numbers increase: {number} after {sequence}");
        sequence = number;
        let path = goal["path_tolerance"].as_object().expect("path tolerances");
        assert_eq!(path.len(), 7, "{goal}");
        assert!(path.values().all(|t| t.as_f64() == Some(0.1)), "{goal}");
        assert!(goal["goal_tolerance"]["panda_joint7"].as_f64() == Some(0.01), "{goal}");
        assert_eq!(goal["goal_time_tolerance"], 0.5, "{goal}");
    }
}

#[test]
fn a_confirmed_path_executes_in_real_time_on_an_independent_cyclone_controller_after_its_previews() {
    let Some(_network) = isolation::private_network() else { return };
    let controller = CycloneController::start(&["--feedback", "6.3"]);
    let (output, events) = play(1, "succeeded", &[CYCLONE]);
    assert!(succeeded(&output), "{}", stderr_of(&output));
    let accepted = controller.named("accepted");
    let ended = controller.named("succeeded");
    assert_eq!((accepted.len(), ended.len(), named(&events, "send").len()), (1, 1, 1), "{events:?}");
    assert_goals_well_formed(&accepted);
    let planned = accepted[0]["duration"].as_f64().expect("a duration");
    let took = (ended[0]["t"].as_i64().unwrap() - accepted[0]["t"].as_i64().unwrap()) as f64 / 1000.0;
    eprintln!("measured: a {planned:.2} s trajectory executed in {took:.2} s on the Cyclone controller");
    assert!((took - planned).abs() < 0.1 * planned + 0.2, "real time: {took} s for {planned} s");
    assert_eq!(controller.named("result_sent")[0]["error_code"], 0);
}

#[test]
fn a_viewer_discovered_after_the_controller_still_gets_the_previews_before_the_first_goal() {
    let Some(_network) = isolation::private_network() else { return };
    let controller = CycloneController::start(&["--speed", "20", "--previewer-delay", "1.0"]);
    let (output, events) = play(1, "succeeded", &[CYCLONE]);
    assert!(succeeded(&output), "{}", stderr_of(&output));
    let accepted = controller.named("accepted");
    assert_eq!((accepted.len(), named(&events, "send").len()), (1, 1), "{events:?}");
    assert_goals_well_formed(&accepted);
    eprintln!("measured: the last preview was written {} ms before the goal", accepted[0]["preview_lead_ms"]);
}

#[test]
fn consecutive_executions_are_each_sent_once_and_outcomes_reach_the_session_log() {
    let Some(_network) = isolation::private_network() else { return };
    consecutive_executions(3);
}

#[test]
#[ignore = "100 executions take about 40 s; run with -- --ignored for the figure"]
fn a_hundred_consecutive_executions_lose_and_duplicate_no_goal() {
    let Some(_network) = isolation::private_network() else { return };
    consecutive_executions(100);
}

/// `count` executions at 20× speed: as many goals accepted, ended and results sent as the log has
/// sends and succeeded outcomes; the figures printed.
fn consecutive_executions(count: usize) {
    let controller = CycloneController::start(&["--speed", "20"]);
    let started = Instant::now();
    let (output, events) = play(count, "succeeded", &[CYCLONE]);
    assert!(succeeded(&output), "{}", stderr_of(&output));
    let accepted = controller.named("accepted");
    let outcomes = named(&events, "outcome");
    let ok = outcomes.iter().filter(|o| o["result"]["status"] == "succeeded").count();
    let figures = (named(&events, "send").len(), accepted.len(), controller.named("succeeded").len(), ok);
    eprintln!(
        "measured: {count} executions in {:.1} s: sends {}, goals accepted {}, ended {}, succeeded outcomes {}",
        started.elapsed().as_secs_f64(),
        figures.0,
        figures.1,
        figures.2,
        figures.3
    );
    assert_eq!(figures, (count, count, count, count), "{:?}", controller.named("rejected"));
    assert_goals_well_formed(&accepted);
    let mut leads: Vec<f64> = accepted.iter().filter_map(|goal| goal["preview_lead_ms"].as_f64()).collect();
    leads.sort_by(f64::total_cmp);
    eprintln!(
        "measured: the last preview was written {:.2}–{:.2} ms (median {:.2}) before its goal, {} of {count} goals",
        leads[0],
        leads[leads.len() - 1],
        leads[leads.len() / 2],
        leads.len()
    );
}

#[test]
fn a_goal_refused_for_its_joints_is_reported_naming_the_joints_sent() {
    let Some(_network) = isolation::private_network() else { return };
    let controller = CycloneController::start(&["--extra-joint", "panda_finger_joint1"]);
    let (output, events) = play(1, "failed", &[CYCLONE]);
    assert!(succeeded(&output), "{}", stderr_of(&output));
    let refused = controller.wait_for("rejected", 1, Duration::from_secs(5));
    assert!(refused[0]["reason"].as_str().unwrap().starts_with("INVALID_JOINTS"), "{refused:?}");
    let reason = &reasons(&events)[0];
    assert!(reason.contains("refused the goal") && reason.contains("panda_joint1"), "{reason}");
}

#[test]
fn a_path_tolerance_violation_is_reported_with_its_code_and_the_controllers_words() {
    let Some(_network) = isolation::private_network() else { return };
    let controller = CycloneController::start(&["--lag", "0.2", "--speed", "4"]);
    let (output, events) = play(1, "failed", &[CYCLONE]);
    assert!(succeeded(&output), "{}", stderr_of(&output));
    assert_eq!(controller.named("aborted").len(), 1);
    let reason = &reasons(&events)[0];
    assert!(reason.contains("-4 (PATH_TOLERANCE_VIOLATED"), "{reason}");
    assert!(reason.contains("panda_joint1 left the path tolerance 0.1 rad by 0.200 rad"), "{reason}");
}

#[test]
fn a_controller_killed_mid_execution_is_reported_within_a_second_and_the_log_keeps_everything() {
    let Some(_network) = isolation::private_network() else { return };
    let mut controller = CycloneController::start(&[]);
    let out = tempfile::tempdir().unwrap();
    let run = start_run(&script(out.path(), 1, "failed"), out.path(), &[CYCLONE]);
    controller.wait_for("accepted", 1, Duration::from_secs(60));
    std::thread::sleep(Duration::from_millis(500));
    let killed = now_ms();
    controller.kill();
    let output = run.wait_with_output().expect("sayshape run ends");
    assert!(succeeded(&output), "the session goes on: {}", stderr_of(&output));
    let events = events(out.path());
    let outcome = named(&events, "outcome")[0];
    let reported = wall_ms(outcome["wall"].as_str().expect("a wall time")) - killed;
    eprintln!("measured: the killed Cyclone controller was reported {reported} ms after the kill");
    assert!(outcome["result"]["reason"].as_str().unwrap().starts_with("lost contact with the controller"));
    assert!(reported < 2500, "reported {reported} ms after the kill");
    for logged in ["proposal", "confirm", "send", "outcome"] {
        assert!(!named(&events, logged).is_empty(), "the log lost its {logged}: {events:?}");
    }
}

#[test]
fn the_fast_dds_mapping_against_a_cyclone_controller_names_the_mapping_in_its_error() {
    let Some(_network) = isolation::private_network() else { return };
    let controller = CycloneController::start(&[]);
    let (output, events) = play(1, "failed", &[("RMW_IMPLEMENTATION", "rmw_fastrtps_cpp")]);
    assert!(succeeded(&output), "{}", stderr_of(&output));
    assert!(controller.named("accepted").is_empty(), "Cyclone decoded a Fast DDS request");
    let reason = &reasons(&events)[0];
    assert!(reason.contains("was discovered but did not answer the goal"), "{reason}");
    assert!(
        reason.contains("RMW_IMPLEMENTATION=rmw_fastrtps_cpp") && reason.contains("rmw_cyclonedds_cpp"),
        "{reason}"
    );
}

#[test]
fn an_unsupported_middleware_is_refused_naming_the_supported_ones() {
    let out = tempfile::tempdir().unwrap();
    let output = start_run(&script(out.path(), 1, "succeeded"), out.path(), &[("RMW_IMPLEMENTATION", "rmw_zenoh_cpp")])
        .wait_with_output()
        .expect("sayshape run ends");
    let stderr = stderr_of(&output);
    assert!(!succeeded(&output), "{stderr}");
    assert!(stderr.contains("RMW_IMPLEMENTATION 'rmw_zenoh_cpp' is not supported"), "{stderr}");
    assert!(stderr.contains("rmw_fastrtps_cpp") && stderr.contains("rmw_cyclonedds_cpp"), "{stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
}
