"""Independent ROS 2 peer on Eclipse Cyclone DDS (PyPI `cyclonedds`) for the interop test.

Subscribes to /joint_states, /sayshape/original_path and /sayshape/reshaped_path with ROS 2
naming on the wire (topic `rt/<name>`, type `<pkg>::msg::dds_::<Type>_`, XCDR1), waits for one
sample of each and prints what it decoded as one JSON object on stdout. Exit status 1 (and the
missing topics on stderr) when something does not arrive within the timeout.

Usage: python3 cyclone_peer.py [timeout_seconds] [domain_id]
"""

import json
import pathlib
import sys
import time

from cyclonedds.domain import DomainParticipant
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic

# The ROS 2 message types are shared with the independent controller (tests/peers/ros_msgs.py).
sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "tests" / "peers"))
from ros_msgs import JointState, Path, qos  # noqa: E402


def path_fields(path):
    return {
        "frame_id": path.header.frame_id,
        "pose_frames": sorted({p.header.frame_id for p in path.poses}),
        "points": [[p.pose.position.x, p.pose.position.y, p.pose.position.z] for p in path.poses],
        "orientations": [
            [p.pose.orientation.x, p.pose.orientation.y, p.pose.orientation.z, p.pose.orientation.w]
            for p in path.poses
        ],
    }


def main():
    timeout = float(sys.argv[1]) if len(sys.argv) > 1 else 10.0
    domain = int(sys.argv[2]) if len(sys.argv) > 2 else 0
    participant = DomainParticipant(domain)
    readers = {
        "joint_state": DataReader(
            participant, Topic(participant, "rt/joint_states", JointState), qos=qos(latched=False)
        ),
        "original_path": DataReader(
            participant, Topic(participant, "rt/sayshape/original_path", Path), qos=qos(latched=True)
        ),
        "reshaped_path": DataReader(
            participant, Topic(participant, "rt/sayshape/reshaped_path", Path), qos=qos(latched=True)
        ),
    }
    received = {}
    deadline = time.monotonic() + timeout
    while len(received) < len(readers) and time.monotonic() < deadline:
        for key, reader in readers.items():
            if key in received:
                continue
            for sample in reader.take(N=1):
                if key == "joint_state":
                    received[key] = {
                        "frame_id": sample.header.frame_id,
                        "stamp_sec": sample.header.stamp.sec,
                        "name": list(sample.name),
                        "position": list(sample.position),
                        "velocity": list(sample.velocity),
                        "effort": list(sample.effort),
                    }
                else:
                    received[key] = path_fields(sample)
        time.sleep(0.02)
    missing = sorted(set(readers) - set(received))
    if missing:
        print(f"cyclone peer: nothing received on {missing} within {timeout} s", file=sys.stderr)
        return 1
    print(json.dumps(received))
    return 0


if __name__ == "__main__":
    sys.exit(main())
