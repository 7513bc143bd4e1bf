"""Independent ROS 2 peer on Eclipse Cyclone DDS (PyPI `cyclonedds`) for the interop test.

Subscribes to /joint_states, /sayshape/original_path and /sayshape/reshaped_path with ROS 2
naming on the wire (topic `rt/<name>`, type `<pkg>::msg::dds_::<Type>_`, XCDR1), waits for one
sample of each and prints what it decoded as one JSON object on stdout. Exit status 1 (and the
missing topics on stderr) when something does not arrive within the timeout.

Usage: python3 cyclone_peer.py [timeout_seconds] [domain_id]
"""

import json
import sys
import time
from dataclasses import dataclass

from cyclonedds.core import Policy, Qos
from cyclonedds.domain import DomainParticipant
from cyclonedds.idl import IdlStruct
from cyclonedds.idl.types import float64, int32, sequence, uint32
from cyclonedds.sub import DataReader
from cyclonedds.topic import Topic
from cyclonedds.util import duration


@dataclass
class Time(IdlStruct, typename="builtin_interfaces::msg::dds_::Time_"):
    sec: int32
    nanosec: uint32


@dataclass
class Header(IdlStruct, typename="std_msgs::msg::dds_::Header_"):
    stamp: Time
    frame_id: str


@dataclass
class JointState(IdlStruct, typename="sensor_msgs::msg::dds_::JointState_"):
    header: Header
    name: sequence[str]
    position: sequence[float64]
    velocity: sequence[float64]
    effort: sequence[float64]


@dataclass
class Point(IdlStruct, typename="geometry_msgs::msg::dds_::Point_"):
    x: float64
    y: float64
    z: float64


@dataclass
class Quaternion(IdlStruct, typename="geometry_msgs::msg::dds_::Quaternion_"):
    x: float64
    y: float64
    z: float64
    w: float64


@dataclass
class Pose(IdlStruct, typename="geometry_msgs::msg::dds_::Pose_"):
    position: Point
    orientation: Quaternion


@dataclass
class PoseStamped(IdlStruct, typename="geometry_msgs::msg::dds_::PoseStamped_"):
    header: Header
    pose: Pose


@dataclass
class Path(IdlStruct, typename="nav_msgs::msg::dds_::Path_"):
    header: Header
    poses: sequence[PoseStamped]


def qos(latched):
    return Qos(
        Policy.Reliability.Reliable(duration(seconds=1)),
        Policy.Durability.TransientLocal if latched else Policy.Durability.Volatile,
        Policy.History.KeepLast(1 if latched else 10),
        Policy.DataRepresentation(use_cdrv0_representation=True),
    )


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
            participant, Topic(participant, "rt/joint_states", JointState), qos=qos(False)
        ),
        "original_path": DataReader(
            participant, Topic(participant, "rt/sayshape/original_path", Path), qos=qos(True)
        ),
        "reshaped_path": DataReader(
            participant, Topic(participant, "rt/sayshape/reshaped_path", Path), qos=qos(True)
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
