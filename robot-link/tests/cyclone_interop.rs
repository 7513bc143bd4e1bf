//! Interop with an independent DDS implementation: a Python peer on Eclipse Cyclone DDS
//! (`tests/cyclone_peer.py`, PyPI `cyclonedds`) receives SimPanda's `/joint_states` and the
//! link's path previews, and the decoded fields are checked here. Runs in a private network
//! namespace. Needs `python3` with `cyclonedds` installed (`python3 -m pip install cyclonedds==11.0.1`).

use std::process::{Command, Stdio};
use std::time::Duration;

use robot_link::kinematics::READY_POSE;
use robot_link::{
    LinkTimeouts, PandaKinematics, Preview, RobotLink, RosConfig, RosLink, SimPanda, SimPandaConfig, isolation,
};

const ORIGINAL: [[f64; 3]; 3] = [[0.40, -0.20, 0.30], [0.45, 0.0, 0.30], [0.40, 0.20, 0.30]];
const RESHAPED: [[f64; 3]; 4] = [[0.40, -0.20, 0.30], [0.50, -0.05, 0.28], [0.50, 0.05, 0.28], [0.40, 0.20, 0.30]];

fn preview() -> Preview {
    Preview { original: ORIGINAL.to_vec(), reshaped: RESHAPED.to_vec(), plan: None }
}

fn points(value: &serde_json::Value) -> Vec<[f64; 3]> {
    value["points"]
        .as_array()
        .expect("points")
        .iter()
        .map(|p| std::array::from_fn(|k| p[k].as_f64().expect("coordinate")))
        .collect()
}

#[test]
fn cyclone_dds_peer_decodes_joint_states_and_path_previews() {
    let Some(_network) = isolation::private_network() else { return };
    let _sim = SimPanda::spawn(SimPandaConfig::default()).expect("sim panda starts");
    let link = RosLink::start(RosConfig::default(), LinkTimeouts::default()).expect("link starts");
    let peer_script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/cyclone_peer.py");
    let mut peer = Command::new("python3")
        .args([peer_script, "10"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("python3 runs (install cyclonedds: python3 -m pip install cyclonedds==11.0.1)");
    // Previews are latched, but keep republishing until the peer has them, in case it matched late.
    let output = loop {
        link.publish_preview(preview()).expect("preview queued");
        std::thread::sleep(Duration::from_millis(200));
        if peer.try_wait().expect("peer status").is_some() {
            break peer.wait_with_output().expect("peer output");
        }
    };
    let stdout = String::from_utf8_lossy(&output.stdout);
    assert!(
        output.status.success(),
        "cyclone peer failed ({}): {}\n{stdout}",
        output.status,
        String::from_utf8_lossy(&output.stderr)
    );
    let decoded: serde_json::Value = serde_json::from_str(stdout.trim()).expect("peer prints JSON");

    let joint_state = &decoded["joint_state"];
    let names: Vec<&str> =
        joint_state["name"].as_array().expect("names").iter().map(|n| n.as_str().expect("name")).collect();
    assert_eq!(names, (1..=7).map(|i| format!("panda_joint{i}")).collect::<Vec<_>>());
    let positions: Vec<f64> =
        joint_state["position"].as_array().expect("positions").iter().map(|p| p.as_f64().expect("f64")).collect();
    assert_eq!(positions, READY_POSE.to_vec());
    assert_eq!(joint_state["velocity"].as_array().map(Vec::len), Some(7));
    assert!(joint_state["stamp_sec"].as_i64().expect("stamp") > 1_600_000_000, "stamp is wall time");

    let down = PandaKinematics::gripper_down();
    for (key, expected) in [("original_path", ORIGINAL.to_vec()), ("reshaped_path", RESHAPED.to_vec())] {
        let path = &decoded[key];
        assert_eq!(path["frame_id"], "panda_link0", "{key}");
        assert_eq!(path["pose_frames"], serde_json::json!(["panda_link0"]), "{key}");
        assert_eq!(points(path), expected, "{key}");
        let orientation = &path["orientations"][0];
        let w = orientation[3].as_f64().expect("w");
        assert!((w - down.w).abs() < 1e-12, "{key}: orientation {orientation}");
    }
}
