//! Keeps DDS traffic of tests on this machine: a test that starts DDS participants calls
//! [`private_network`] first.
//!
//! For tests only, so behind the `test-support` feature: a crate whose tests use it turns the
//! feature on in its dev-dependencies
//! (`robot-link = { workspace = true, features = ["test-support"] }`).
//!
//! ```no_run
//! #[test]
//! fn talks_dds() {
//!     let Some(_network) = robot_link::isolation::private_network() else { return };
//!     // … only reached inside a private network namespace …
//! }
//! ```
//!
//! Outside a private namespace the helper re-runs the current test binary for just this test
//! under `unshare -n` (loopback up with multicast, 224.0.0.0/4 routed to it), waits for it and
//! panics with the child's output if it failed; the caller then returns. Inside the namespace
//! (only `lo` in `/proc/self/net/dev`) it returns a guard and the test runs. Needs root (as on
//! CI), util-linux `unshare` and iproute2 `ip`.

use std::process::Command;

/// Marks the child process so that a namespace that still shows other interfaces is an error
/// rather than an endless chain of re-runs.
const CHILD_MARKER: &str = "SAYSHAPE_PRIVATE_NETWORK_CHILD";

/// Proof that this process runs in a private network namespace with only loopback.
#[derive(Debug)]
pub struct PrivateNetwork {
    _private: (),
}

/// The network interfaces this process sees (its namespace's `/proc/self/net/dev`).
pub fn visible_interfaces() -> Vec<String> {
    std::fs::read_to_string("/proc/self/net/dev")
        .unwrap_or_default()
        .lines()
        .skip(2)
        .filter_map(|line| line.split(':').next().map(|name| name.trim().to_owned()))
        .filter(|name| !name.is_empty())
        .collect()
}

/// Whether this process sees no network interface but loopback.
pub fn in_private_network() -> bool {
    visible_interfaces() == ["lo"]
}

/// `Some` inside a private network namespace (run the test); `None` after the test has been
/// re-run successfully in one (return).
///
/// # Panics
/// When the re-run test failed (with its output), or `unshare` cannot run.
pub fn private_network() -> Option<PrivateNetwork> {
    if in_private_network() {
        // Loopback may still be down or without multicast if someone else made the namespace.
        let _ = Command::new("sh").args(["-c", LOOPBACK_SETUP]).status();
        return Some(PrivateNetwork { _private: () });
    }
    assert!(
        std::env::var_os(CHILD_MARKER).is_none(),
        "re-ran inside `unshare -n` but still see interfaces {:?}",
        visible_interfaces()
    );
    let test_name = std::thread::current()
        .name()
        .filter(|name| *name != "main")
        .map(str::to_owned)
        .expect("private_network() must be called from a libtest test thread (its name is the test's name)");
    let binary = std::env::current_exe().expect("the test binary's path");
    let script = format!("{LOOPBACK_SETUP}; exec \"$0\" \"$@\"");
    let output = Command::new("unshare")
        .args(["-n", "sh", "-c", &script])
        .arg(&binary)
        .args([test_name.as_str(), "--exact", "--include-ignored", "--nocapture", "--test-threads=1"])
        .env(CHILD_MARKER, "1")
        .output()
        .unwrap_or_else(|error| panic!("cannot run `unshare -n` (needs root and util-linux): {error}"));
    let stdout = String::from_utf8_lossy(&output.stdout);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        output.status.success() && stdout.contains("1 passed"),
        "test `{test_name}` failed in its private network namespace ({}):\n--- stdout ---\n{stdout}\n--- stderr ---\n{stderr}",
        output.status
    );
    // What the test printed (its measured figures) shows where the caller's output does.
    eprint!("{stderr}");
    None
}

/// Loopback up, multicast on, multicast routed to it.
const LOOPBACK_SETUP: &str = "ip link set lo up && ip link set lo multicast on && ip route replace 224.0.0.0/4 dev lo";

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn isolated_test_sees_only_loopback_with_multicast() {
        let Some(_network) = private_network() else { return };
        assert_eq!(visible_interfaces(), ["lo"]);
        // /sys may still show the host's view inside the namespace, so ask `ip`.
        let link = Command::new("ip").args(["link", "show", "lo"]).output().expect("ip");
        let link = String::from_utf8_lossy(&link.stdout);
        assert!(link.contains("MULTICAST") && link.contains("UP"), "lo: {link}");
    }
}
