//! Helpers for the end-to-end tests in `tests/tests/`: they drive the built `sayshape` binary.

use std::ffi::OsStr;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant, SystemTime, UNIX_EPOCH};

/// The workspace root.
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).parent().expect("tests/ is in the workspace").to_owned()
}

/// The `sayshape` binary built next to this test executable (same profile).
///
/// Panics with the command to run when it has not been built.
pub fn sayshape_binary() -> PathBuf {
    let exe = std::env::current_exe().expect("the test executable has a path");
    let profile_dir = exe.parent().and_then(Path::parent).expect("test executables live in target/<profile>/deps");
    let binary = profile_dir.join("sayshape");
    assert!(
        binary.is_file(),
        "{} is missing: build it with `cargo build -p sayshape` (cargo xtask test does)",
        binary.display()
    );
    binary
}

/// A `sayshape` command run from the workspace root.
pub fn sayshape() -> Command {
    let mut command = Command::new(sayshape_binary());
    command.current_dir(workspace_root());
    command
}

/// Runs `command` and returns its output, panicking with both streams if it fails.
pub fn run_ok(command: &mut Command) -> Output {
    let output = command.output().unwrap_or_else(|error| panic!("{command:?} does not start: {error}"));
    assert!(
        output.status.success(),
        "{command:?} failed ({})\nstdout:\n{}\nstderr:\n{}",
        output.status,
        String::from_utf8_lossy(&output.stdout),
        String::from_utf8_lossy(&output.stderr)
    );
    output
}

/// Runs `command`, expects it to fail, and returns its standard error.
pub fn run_err(command: &mut Command) -> String {
    let output = command.output().expect("sayshape starts");
    assert!(
        !output.status.success(),
        "{command:?} should have failed\nstdout:\n{}",
        String::from_utf8_lossy(&output.stdout)
    );
    String::from_utf8_lossy(&output.stderr).into_owned()
}

/// A file or directory under `tests/fixtures/`.
pub fn fixture(relative: &str) -> PathBuf {
    workspace_root().join("tests").join("fixtures").join(relative)
}

/// The files in `dir` (not its subdirectories) whose extension is `extension`, sorted.
pub fn files_with_extension(dir: &Path, extension: &str) -> Vec<PathBuf> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .expect("the output directory exists")
        .map(|entry| entry.expect("a directory entry").path())
        .filter(|path| path.extension().is_some_and(|found| found == extension))
        .collect();
    files.sort();
    files
}

/// Replays `script` (relative to the workspace root) with `sayshape run` against SimPanda at four
/// times real time, writing into `out`; returns what it printed. Call it inside a private network
/// (`robot_link::isolation::private_network`).
pub fn replay_script(script: &str, out: &Path) -> String {
    let replay = run_ok(sayshape().args(["run", script, "--sim-time-scale", "4", "--out"]).arg(out));
    String::from_utf8(replay.stdout).expect("sayshape prints UTF-8")
}

/// The `event` kinds of session log `log` (one JSON event per line) that are among `kept`, in order.
pub fn event_kinds(log: &str, kept: &[&str]) -> Vec<String> {
    log.lines()
        .map(|line| serde_json::from_str::<serde_json::Value>(line).expect("a session log line is JSON"))
        .filter_map(|event| event["event"].as_str().map(String::from))
        .filter(|kind| kept.contains(&kind.as_str()))
        .collect()
}

/// The JSON study table of the session logs in `sessions` (`sayshape study export --format json`).
pub fn export_study_json(sessions: &Path) -> Vec<u8> {
    run_ok(sayshape().args(["study", "export", "--format", "json", "--sessions"]).arg(sessions)).stdout
}

/// Runs the stock Rerun CLI (usage analytics off; `python3 -m pip install rerun-sdk==0.36.3`)
/// and returns its standard output, panicking with both streams when it fails.
fn rerun(args: &[&OsStr]) -> String {
    let output = run_ok(Command::new("rerun").args(args).env("CI", "1"));
    String::from_utf8_lossy(&output.stdout).into_owned()
}

/// Whether the stock Rerun CLI accepts the recording `rrd` (`rerun rrd verify`).
pub fn recording_verifies(rrd: &Path) -> bool {
    Command::new("rerun")
        .args(["rrd".as_ref(), "verify".as_ref(), rrd.as_os_str()])
        .env("CI", "1")
        .output()
        .expect("the stock Rerun CLI runs (python3 -m pip install rerun-sdk==0.36.3)")
        .status
        .success()
}

/// Checks the Rerun recording `rrd` with the stock CLI (`rerun rrd verify`) and that
/// `rerun rrd print` lists every one of `entities`; panics naming the first one missing.
pub fn assert_recording_holds(rrd: &Path, entities: &[&str]) {
    rerun(&["rrd".as_ref(), "verify".as_ref(), rrd.as_os_str()]);
    let contents = rerun(&["rrd".as_ref(), "print".as_ref(), rrd.as_os_str()]);
    for entity in entities {
        assert!(
            contents.contains(&format!("/{entity}")),
            "{entity} is missing from the recording {}:\n{contents}",
            rrd.display()
        );
    }
}

/// `sayshape sim-panda` running as its own process (the controller of the fault tests), with the
/// lines it prints collected as they come; killed (SIGKILL) when dropped.
pub struct SimPandaProcess {
    child: Child,
    lines: Arc<Mutex<Vec<String>>>,
}

impl SimPandaProcess {
    /// Starts `sayshape sim-panda` with `args` and waits until it serves. Call it inside a
    /// private network (`robot_link::isolation::private_network`).
    pub fn start(args: &[&str]) -> SimPandaProcess {
        let mut child =
            sayshape().arg("sim-panda").args(args).stderr(Stdio::piped()).spawn().expect("sayshape sim-panda starts");
        let lines = Arc::new(Mutex::new(Vec::new()));
        let stderr = child.stderr.take().expect("piped stderr");
        let collected = Arc::clone(&lines);
        std::thread::spawn(move || {
            for line in BufReader::new(stderr).lines().map_while(Result::ok) {
                collected.lock().unwrap_or_else(PoisonError::into_inner).push(line);
            }
        });
        let process = SimPandaProcess { child, lines };
        process.wait_for_line("serving", Duration::from_secs(30));
        process
    }

    /// Every line printed so far.
    pub fn lines(&self) -> Vec<String> {
        self.lines.lock().unwrap_or_else(PoisonError::into_inner).clone()
    }

    /// Waits for a printed line containing `text`; panics with what was printed after `limit`.
    pub fn wait_for_line(&self, text: &str, limit: Duration) -> String {
        let deadline = Instant::now() + limit;
        loop {
            if let Some(line) = self.lines().into_iter().find(|line| line.contains(text)) {
                return line;
            }
            assert!(Instant::now() < deadline, "sim-panda never printed '{text}': {:?}", self.lines());
            std::thread::sleep(Duration::from_millis(10));
        }
    }

    /// Sends `signal` (`-KILL`, `-STOP`) to the process.
    pub fn signal(&self, signal: &str) {
        let sent = Command::new("kill").args([signal, &self.child.id().to_string()]).status().expect("kill runs");
        assert!(sent.success(), "kill {signal} failed");
    }
}

impl Drop for SimPandaProcess {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Milliseconds since the Unix epoch of a session log's `wall` time (`2026-05-04T11:00:35.050Z`,
/// UTC, milliseconds), the format `sayshape sim-panda` prints too.
pub fn wall_ms(wall: &str) -> i64 {
    let number = |range: std::ops::Range<usize>| -> i64 {
        wall.get(range).and_then(|text| text.parse().ok()).unwrap_or_else(|| panic!("not a wall time: {wall}"))
    };
    let (year, month, day) = (number(0..4), number(5..7), number(8..10));
    // Days from the civil date (Howard Hinnant's algorithm).
    let (y, m) = if month <= 2 { (year - 1, month + 9) } else { (year, month - 3) };
    let era = y.div_euclid(400);
    let year_of_era = y - era * 400;
    let day_of_year = (153 * m + 2) / 5 + day - 1;
    let day_of_era = year_of_era * 365 + year_of_era / 4 - year_of_era / 100 + day_of_year;
    let days = era * 146_097 + day_of_era - 719_468;
    let seconds = days * 86_400 + number(11..13) * 3600 + number(14..16) * 60 + number(17..19);
    seconds * 1000 + number(20..23)
}

/// Milliseconds since the Unix epoch now.
pub fn now_ms() -> i64 {
    let since = SystemTime::now().duration_since(UNIX_EPOCH).expect("after 1970");
    i64::try_from(since.as_millis()).expect("in range")
}
