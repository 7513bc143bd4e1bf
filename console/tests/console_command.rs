//! `sayshape console` as a user starts it: options, bad input, and no terminal.

use std::process::{Command, Output};

fn sayshape(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sayshape")).args(args).output().expect("the sayshape binary runs")
}

fn stderr(output: &Output) -> String {
    String::from_utf8_lossy(&output.stderr).into_owned()
}

#[test]
fn console_help_names_the_scene_and_study_options() {
    let output = sayshape(&["console", "--help"]);
    assert!(output.status.success(), "{}", stderr(&output));
    let help = String::from_utf8_lossy(&output.stdout);
    for option in ["--scene", "--participant", "--interface", "--trial"] {
        assert!(help.contains(option), "{option} missing from:\n{help}");
    }
}

#[test]
fn console_without_a_terminal_fails_with_one_clear_line() {
    let output = sayshape(&["console"]);
    assert!(!output.status.success());
    let message = stderr(&output);
    assert!(message.contains("needs an interactive terminal"), "{message}");
    assert_eq!(message.lines().count(), 1, "{message}");
}

#[test]
fn console_names_a_missing_scene_file() {
    let output = sayshape(&["console", "--scene", "/nonexistent/kitchen.toml"]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("/nonexistent/kitchen.toml"), "{}", stderr(&output));
}

#[test]
fn console_names_the_problem_in_an_invalid_scene() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.toml");
    std::fs::write(&path, "name = \"bad\"\n[table]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n").unwrap();
    let output = sayshape(&["console", "--scene", path.to_str().unwrap()]);
    assert!(!output.status.success());
    assert!(stderr(&output).contains("trajectory"), "{}", stderr(&output));
}
