//! A session killed mid-way: its session log keeps every flushed event and the study export
//! reports its unmarked trial; its Rerun recording, cut without a footer, fails the stock
//! `rerun rrd verify` until the next session started in the same directory mends it. Runs in its
//! own private network namespace (the sessions start SimPanda).

use std::path::Path;

use robot_link::isolation;
use sayshape_e2e::{assert_recording_holds, files_with_extension, recording_verifies, replay_script, run_ok, sayshape};

/// Makes `log` and `rrd` look like a session killed with `kill -9`: the log loses its last
/// records (the last trial's mark and the session end), the recording its tail and footer.
fn crash(log: &Path, rrd: &Path) {
    let text = std::fs::read_to_string(log).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let kept = lines.iter().rposition(|line| line.contains("\"event\":\"trial_marked\"")).unwrap();
    std::fs::write(log, lines[..kept].iter().map(|line| format!("{line}\n")).collect::<String>()).unwrap();
    let bytes = std::fs::read(rrd).unwrap();
    std::fs::write(rrd, &bytes[..bytes.len() * 3 / 5]).unwrap();
}

#[test]
fn a_crashed_sessions_recording_is_mended_by_the_next_session_and_its_partial_trial_is_exported() {
    let Some(_network) = isolation::private_network() else { return };
    let out = tempfile::tempdir().unwrap();
    replay_script("recordings/scripts/bartender_draw.toml", out.path());
    let log = files_with_extension(out.path(), "jsonl").pop().unwrap();
    let rrd = log.with_extension("rrd");
    crash(&log, &rrd);
    assert!(!recording_verifies(&rrd), "a recording cut mid-way must fail the stock check");

    let next = out.path().join("next.toml");
    std::fs::write(&next, "participant = \"P09\"\ninterface = \"draw\"\n").unwrap();
    let started = run_ok(sayshape().arg("run").arg(&next).arg("--out").arg(out.path()));
    let stderr = String::from_utf8_lossy(&started.stderr);
    assert!(stderr.contains("mended"), "{stderr}");
    assert_recording_holds(&rrd, &["world/table", "world/paths/original", "log/study"]);

    let csv = run_ok(sayshape().args(["study", "export", "--format", "csv", "--sessions"]).arg(out.path())).stdout;
    let csv = String::from_utf8(csv).unwrap();
    assert!(csv.contains("unmarked,P01,draw,1,,,,"), "{csv}");
}
