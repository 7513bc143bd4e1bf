//! Helpers for the end-to-end tests in `tests/tests/`: they drive the built `sayshape` binary.

use std::ffi::OsStr;
use std::path::{Path, PathBuf};
use std::process::{Command, Output};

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
