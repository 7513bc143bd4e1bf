//! `cargo xtask`: the project's two set-up commands (the cargo-xtask pattern).
//!
//! - `cargo xtask demo`: installs what is missing, then runs the sayshape console on the demo scene.
//! - `cargo xtask test`: checks the formatting, installs what is missing, lints with clippy,
//!   fetches the pinned models, then runs the whole test suite; every test that starts DDS
//!   participants isolates itself in a private network namespace, so no test packet can leave the
//!   machine.
//! - `cargo xtask fuzz [--minutes N] [PARSER...]`: runs each parser's fuzz harness (the same
//!   tests `cargo test` runs briefly) for N minutes (default 10) and reports the cases run.
//!
//! Both set-up commands are idempotent: on a machine that already has everything they only check
//! and go on.

use std::ffi::OsString;
use std::path::PathBuf;
use std::process::{Command, ExitCode};

/// Debian packages the workspace needs to build (whisper.cpp, ALSA for the microphone, fonts).
const APT_PACKAGES: &[&str] = &[
    "cmake",
    "clang",
    "libclang-dev",
    "pkg-config",
    "libasound2-dev",
    "libfontconfig1-dev",
    "libfreetype-dev",
    "iproute2",
];

/// The rustup components the checks of `cargo xtask test` need, each with the cargo subcommand
/// that runs it.
const RUST_COMPONENTS: &[(&str, &str)] = &[("rustfmt", "fmt"), ("clippy", "clippy")];

/// Each parser's fuzz harness: its name and the `cargo test` arguments that run only it.
const FUZZ_HARNESSES: &[(&str, &[&str])] = &[
    ("scene", &["-p", "reshaper", "--test", "fuzz_scene"]),
    ("model-config", &["-p", "reshaper", "--test", "fuzz_model_config"]),
    ("wav", &["-p", "speech", "--test", "fuzz_wav"]),
    ("script", &["-p", "sayshape", "--bin", "sayshape", "--", "script::fuzz::"]),
    ("session", &["-p", "sayshape", "--bin", "sayshape", "--", "logs::session::reader::fuzz::"]),
];

/// Python packages the tests drive: an independent DDS peer and the stock Rerun CLI.
const PIP_TEST_PACKAGES: &[(&str, &str)] =
    &[("cyclonedds==11.0.1", "import cyclonedds"), ("rerun-sdk==0.36.3", "import rerun")];

fn main() -> ExitCode {
    let mut args = std::env::args_os().skip(1);
    let task = args.next().and_then(|a| a.into_string().ok());
    let rest: Vec<OsString> = args.collect();
    let result = match task.as_deref() {
        Some("demo") => demo(&rest),
        Some("test") => test(&rest),
        Some("setup") => setup(false),
        Some("fuzz") => fuzz(&rest),
        _ => {
            eprintln!(
                "usage: cargo xtask <task>\n\n\
                 tasks:\n  \
                 demo [ARGS]  install what is missing, then run `sayshape [ARGS]` (the console on the demo scene)\n  \
                 test [ARGS]  check formatting, install what is missing, run clippy and fetch the models, then run the whole test suite\n  \
                 setup        only install what is missing (apt packages)\n  \
                 fuzz [--minutes N] [PARSER...]  fuzz each parser (scene, model-config, wav, script, session) for N minutes (default 10)"
            );
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(message) => {
            eprintln!("xtask: {message}");
            ExitCode::FAILURE
        }
    }
}

/// The workspace root (the parent of this crate's directory).
/// The workspace root: the parent of the xtask package `cargo run` started this from (cargo sets
/// `CARGO_MANIFEST_DIR` when it runs a binary), else of the one it was compiled in. Reading it at
/// run time matters when checkouts share a target directory: a binary built in another clone would
/// otherwise build and test that clone.
fn root() -> PathBuf {
    let manifest_dir =
        std::env::var_os("CARGO_MANIFEST_DIR").map_or_else(|| env!("CARGO_MANIFEST_DIR").into(), PathBuf::from);
    manifest_dir.parent().expect("xtask lives in the workspace").to_owned()
}

fn cargo() -> Command {
    let mut command = Command::new(std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into()));
    command.current_dir(root());
    command
}

fn run(command: &mut Command) -> Result<(), String> {
    let shown = format!("{command:?}");
    let status = command.status().map_err(|e| format!("cannot start {shown}: {e}"))?;
    if status.success() { Ok(()) } else { Err(format!("{shown} failed ({status})")) }
}

/// Runs one check of `cargo xtask test`; a failure names the check and how to fix it.
fn check(name: &str, command: &mut Command, fix: &str) -> Result<(), String> {
    eprintln!("xtask: {name}");
    run(command).map_err(|error| format!("{name} failed: {error}; {fix}"))
}

fn succeeds(command: &mut Command) -> bool {
    command.output().map(|out| out.status.success()).unwrap_or(false)
}

fn is_root() -> bool {
    Command::new("id").arg("-u").output().is_ok_and(|out| out.stdout.trim_ascii() == b"0")
}

/// Installs the Debian packages that are missing (as root), or says which to install.
fn setup(with_test_packages: bool) -> Result<(), String> {
    let missing: Vec<&str> = APT_PACKAGES
        .iter()
        .copied()
        .filter(|package| {
            let output = Command::new("dpkg-query").args(["-W", "-f=${Status}", package]).output();
            !output.is_ok_and(|out| String::from_utf8_lossy(&out.stdout).contains("install ok installed"))
        })
        .collect();
    if !missing.is_empty() {
        if !is_root() {
            return Err(format!(
                "missing Debian packages: {}; install them with `sudo apt-get install -y {}`",
                missing.join(" "),
                missing.join(" ")
            ));
        }
        eprintln!("xtask: installing Debian packages: {}", missing.join(" "));
        run(Command::new("apt-get").arg("update").arg("-qq"))?;
        run(Command::new("apt-get")
            .args(["install", "-y", "-qq", "--no-install-recommends"])
            .args(&missing)
            .env("DEBIAN_FRONTEND", "noninteractive"))?;
    }
    if with_test_packages {
        for (requirement, probe) in PIP_TEST_PACKAGES {
            let (name, version) = requirement.split_once("==").expect("pinned");
            let installed = succeeds(Command::new("python3").args(["-c", probe]))
                && Command::new("python3")
                    .args(["-m", "pip", "show", name])
                    .output()
                    .is_ok_and(|out| String::from_utf8_lossy(&out.stdout).contains(&format!("Version: {version}")));
            if !installed {
                eprintln!("xtask: installing {requirement} for the tests");
                run(Command::new("python3").args(["-m", "pip", "install", "--quiet", requirement]))?;
            }
        }
    }
    Ok(())
}

/// Adds the rustup components the checks need that are missing (rustfmt, clippy), or says which
/// to install where there is no rustup.
fn ensure_rust_components() -> Result<(), String> {
    let missing: Vec<&str> = RUST_COMPONENTS
        .iter()
        .filter(|(_, subcommand)| !succeeds(cargo().args([subcommand, "--version"])))
        .map(|(component, _)| *component)
        .collect();
    if missing.is_empty() {
        return Ok(());
    }
    if !succeeds(Command::new("rustup").arg("--version")) {
        return Err(format!(
            "missing Rust components: {}; install them with your Rust toolchain (rustup: `rustup component add {}`)",
            missing.join(" "),
            missing.join(" ")
        ));
    }
    eprintln!("xtask: installing Rust components: {}", missing.join(" "));
    run(Command::new("rustup").args(["component", "add"]).args(&missing).current_dir(root()))
}

fn demo(args: &[OsString]) -> Result<(), String> {
    setup(false)?;
    run(cargo().args(["run", "--quiet", "--package", "sayshape", "--bin", "sayshape", "--"]).args(args))
}

fn test(args: &[OsString]) -> Result<(), String> {
    ensure_rust_components()?;
    check("format check", cargo().args(["fmt", "--all", "--check"]), "run `cargo fmt --all` and commit the result")?;
    setup(true)?;
    run(cargo().args(["build", "--workspace", "--tests", "--bins"]))?;
    // After the build, which fetched every dependency, so it runs offline like the tests.
    check(
        "clippy",
        cargo().args(["clippy", "--workspace", "--all-targets", "--offline", "--", "-D", "warnings"]),
        "fix the warnings above",
    )?;
    run(cargo().args(["run", "--quiet", "--package", "sayshape", "--bin", "sayshape", "--", "models", "fetch"]))?;
    // Every test that starts DDS participants re-runs itself in its own private network
    // namespace (`robot_link::isolation`, behind robot-link's `test-support` feature, which the
    // dev-dependencies of every crate whose tests use it turn on), so no packet leaves the
    // machine and no two tests' participants meet. One namespace around the whole suite would
    // let them meet.
    run(cargo().args(["test", "--workspace", "--offline"]).args(args))
}

/// `cargo xtask fuzz [--minutes N] [PARSER...]`: every named harness (all by default) for N
/// minutes each, from a fresh seed; prints each harness's cases and where failing inputs went.
fn fuzz(args: &[OsString]) -> Result<(), String> {
    let (minutes, parsers) = fuzz_arguments(args)?;
    let dir = root().join("target").join("fuzz");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    let report = dir.join("report.txt");
    let _ = std::fs::remove_file(&report);
    let seed = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(1, |t| t.as_secs());
    let mut failed = Vec::new();
    for (name, test_args) in FUZZ_HARNESSES.iter().filter(|(name, _)| parsers.is_empty() || parsers.contains(name)) {
        eprintln!("xtask: fuzzing the {name} parser for {minutes} min (seed {seed})");
        let (cargo_args, filter) = match test_args.iter().position(|arg| *arg == "--") {
            Some(at) => (&test_args[..at], &test_args[at + 1..]),
            None => (*test_args, &[][..]),
        };
        let ran = run(cargo()
            .args(["test", "--offline"])
            .args(cargo_args)
            .arg("--")
            .args(filter)
            .env("SAYSHAPE_FUZZ_SECONDS", format!("{}", (minutes * 60.0).round() as u64))
            .env("SAYSHAPE_FUZZ_SEED", seed.to_string())
            .env("SAYSHAPE_FUZZ_REPORT", &report)
            .env("SAYSHAPE_FUZZ_FAILURES", dir.join("failures")));
        if ran.is_err() {
            failed.push(*name);
        }
    }
    let lines = std::fs::read_to_string(&report).unwrap_or_default();
    eprintln!("xtask: cases run per parser (also in {}):\n{lines}", report.display());
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!(
            "the fuzzing of {} failed; the inputs are in {}",
            failed.join(", "),
            dir.join("failures").display()
        ))
    }
}

/// The minutes per harness and the harnesses named (none: all).
fn fuzz_arguments(args: &[OsString]) -> Result<(f64, Vec<&'static str>), String> {
    let mut minutes = 10.0;
    let mut parsers = Vec::new();
    let mut args = args.iter().map(|arg| arg.to_string_lossy());
    while let Some(arg) = args.next() {
        if arg == "--minutes" {
            let value = args.next().ok_or("--minutes needs a number")?;
            minutes = value
                .parse()
                .ok()
                .filter(|m: &f64| *m > 0.0 && m.is_finite())
                .ok_or_else(|| format!("--minutes {value}: give a positive number of minutes"))?;
        } else if let Some((name, _)) = FUZZ_HARNESSES.iter().find(|(name, _)| *name == arg) {
            parsers.push(*name);
        } else {
            let known: Vec<&str> = FUZZ_HARNESSES.iter().map(|(name, _)| *name).collect();
            return Err(format!("unknown fuzz argument {arg}; parsers: {}", known.join(", ")));
        }
    }
    Ok((minutes, parsers))
}
