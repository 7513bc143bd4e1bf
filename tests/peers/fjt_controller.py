"""An independent FollowJointTrajectory controller on the Eclipse Cyclone DDS Python binding,
laid out on the wire as a ros2_control cell running RMW_IMPLEMENTATION=rmw_cyclonedds_cpp does:
no ros2-client, no sayshape code. It behaves as joint_trajectory_controller does:

- serves `<controller>/follow_joint_trajectory` (send_goal, get_result, cancel_goal with the
  rmw_cyclonedds request header, feedback, status) and publishes `/joint_states` (50 Hz);
- refuses at send_goal a goal whose joint set is not its own, or whose points are malformed;
- executes an accepted goal in real time (`--speed` scales it), feedback at 20 Hz, a new goal
  preempting the running one, a cancel stopping the arm where it is;
- aborts with PATH_TOLERANCE_VIOLATED when a joint's tracking error (`--lag`) exceeds the path
  tolerance sent with the goal, and ends SUCCESSFUL otherwise;
- listens to the previews (`sayshape/original_path`, `sayshape/reshaped_path`,
  `display_planned_path`) and says, for each goal, which previews were written before it (by the
  source timestamps of both), how long before, and whether the previewed plan is the trajectory
  that came. `--previewer-delay` creates those readers only some time after start, as a viewer
  that discovery finds after the controller.

It prints one JSON object per line on stdout (`event`, wall time `t` in ms, details) and runs
until killed.

Usage: python3 fjt_controller.py [--domain N] [--controller NAME] [--joint-prefix P]
       [--speed S] [--feedback 4|6.3] [--lag RAD] [--extra-joint NAME]... [--previewer-delay S]
"""

import argparse
import json
import math
import sys
import time

from cyclonedds.domain import DomainParticipant
from cyclonedds.pub import DataWriter
from cyclonedds.sub import DataReader, InvalidSample
from cyclonedds.topic import Topic

import ros_msgs as m

# action_msgs/GoalStatus
EXECUTING, CANCELING, SUCCEEDED, CANCELED, ABORTED = 2, 3, 4, 5, 6
TERMINAL = (SUCCEEDED, CANCELED, ABORTED)
# control_msgs/FollowJointTrajectory result codes
SUCCESSFUL, PATH_TOLERANCE_VIOLATED = 0, -4
# action_msgs/CancelGoal return codes
ERROR_NONE, ERROR_UNKNOWN_GOAL_ID, ERROR_GOAL_TERMINATED = 0, 2, 3
READY_POSE = [0.0, -math.pi / 4, 0.0, -3 * math.pi / 4, 0.0, math.pi / 2, math.pi / 4]
PREVIEWS = {"original": "sayshape/original_path", "reshaped": "sayshape/reshaped_path", "display": "display_planned_path"}
JOINT_STATE_PERIOD, FEEDBACK_PERIOD, LOOP_PERIOD = 0.02, 0.05, 0.002


def emit(event, **details):
    print(json.dumps({"event": event, "t": int(time.time() * 1000), **details}), flush=True)


def wall_stamp():
    now = time.time()
    return m.Time(sec=int(now), nanosec=int((now % 1) * 1e9))


def seconds(duration):
    return duration.sec + duration.nanosec * 1e-9


class Goal:
    """One accepted goal: its trajectory in the controller's joint order, and how it runs."""

    def __init__(self, goal_id, request, order, speed):
        trajectory = request.goal.trajectory
        self.id = goal_id
        self.stamp = wall_stamp()
        self.times = [seconds(p.time_from_start) for p in trajectory.points]
        self.positions = [[p.positions[i] for i in order] for p in trajectory.points]
        names = trajectory.joint_names
        self.path_tolerance = {t.name: t.position for t in request.goal.path_tolerance}
        self.goal_tolerance = {t.name: t.position for t in request.goal.goal_tolerance}
        self.goal_time = seconds(request.goal.goal_time_tolerance)
        self.names = [names[i] for i in order]
        self.started = time.monotonic()
        self.speed = speed
        self.status = EXECUTING
        self.result = m.FollowJointTrajectoryResult()

    def elapsed(self):
        return (time.monotonic() - self.started) * self.speed

    def desired(self, t):
        """The commanded positions at trajectory time `t` (linear between points)."""
        if t <= self.times[0]:
            return list(self.positions[0])
        for k in range(1, len(self.times)):
            if t <= self.times[k]:
                span = self.times[k] - self.times[k - 1]
                a = (t - self.times[k - 1]) / span if span > 0 else 1.0
                return [p0 + a * (p1 - p0) for p0, p1 in zip(self.positions[k - 1], self.positions[k])]
        return list(self.positions[-1])

    def info(self):
        return m.GoalInfo(goal_id=m.UUID(uuid=list(self.id)), stamp=self.stamp)


def refusal(request, joints):
    """Why joint_trajectory_controller would refuse this goal at send_goal; None when it would not."""
    trajectory = request.goal.trajectory
    names = list(trajectory.joint_names)
    if sorted(names) != sorted(joints):
        return f"INVALID_JOINTS: the goal's joints {names} are not the controller's {joints}"
    if not trajectory.points:
        return "INVALID_GOAL: the trajectory has no points"
    times = [seconds(p.time_from_start) for p in trajectory.points]
    if any(b <= a for a, b in zip(times, times[1:])):
        return "INVALID_GOAL: time_from_start does not increase"
    if any(len(p.positions) != len(names) for p in trajectory.points):
        return "INVALID_GOAL: a point's positions do not match the joint names"
    return None


class Controller:
    def __init__(self, args):
        self.args = args
        self.joints = [f"{args.joint_prefix}joint{i}" for i in range(1, 8)] + args.extra_joint
        self.positions = list(READY_POSE) + [0.0] * len(args.extra_joint)
        self.velocities = [0.0] * len(self.joints)
        self.goal = None
        self.ended = []  # terminal goals, newest last (their status stays published)
        self.pending_results = []  # (request header, goal id)
        self.previews = []  # (key, source timestamp ns, sample), oldest first
        self.last_goal_written = 0
        self.seen_goal_ids = set()
        self.stepped = time.monotonic()
        self.setup_entities()

    def setup_entities(self):
        self.participant = DomainParticipant(self.args.domain)
        action = f"{self.args.controller}/follow_joint_trajectory/_action"
        reader, writer = self.reader, self.writer
        feedback = m.FeedbackMessage63 if self.args.feedback == "6.3" else m.FeedbackMessage
        self.feedback_type = feedback
        self.send_goal = reader(f"rq/{action}/send_goalRequest", m.SendGoalRequest, depth=100)
        self.send_goal_reply = writer(f"rr/{action}/send_goalReply", m.SendGoalResponse, depth=100)
        self.get_result = reader(f"rq/{action}/get_resultRequest", m.GetResultRequest, depth=100)
        self.get_result_reply = writer(f"rr/{action}/get_resultReply", m.GetResultResponse, depth=100)
        self.cancel = reader(f"rq/{action}/cancel_goalRequest", m.CancelGoalRequest, depth=100)
        self.cancel_reply = writer(f"rr/{action}/cancel_goalReply", m.CancelGoalResponse, depth=100)
        self.feedback = writer(f"rt/{action}/feedback", feedback)
        self.status = writer(f"rt/{action}/status", m.GoalStatusArray, latched=True)
        self.joint_states = writer("rt/joint_states", m.JointState)
        self.preview_readers = {}
        self.previewer_due = time.monotonic() + self.args.previewer_delay

    def reader(self, name, kind, **qos):
        return DataReader(self.participant, Topic(self.participant, name, kind), qos=m.qos(**qos))

    def writer(self, name, kind, **qos):
        return DataWriter(self.participant, Topic(self.participant, name, kind), qos=m.qos(**qos))

    def create_preview_readers(self):
        """The readers of the previews, latched as RViz's displays are."""
        self.preview_readers = {
            key: self.reader(f"rt/{topic}", m.DisplayTrajectory if key == "display" else m.Path, latched=True)
            for key, topic in PREVIEWS.items()
        }

    # --- services -------------------------------------------------------------------------

    def on_send_goal(self, request):
        goal_id = bytes(request.goal_id.uuid)
        header = {"client_id": request.client_id, "sequence_number": request.sequence_number}
        reason = refusal(request, self.joints)
        trajectory = request.goal.trajectory
        written = request.sample_info.source_timestamp
        before = [(key, ts, sample) for key, ts, sample in self.previews if self.last_goal_written < ts < written]
        displays = [sample for key, _, sample in before if key == "display"]
        display = displays[-1] if displays else None
        previewed = display is not None and display_matches(display, trajectory)
        details = {
            "goal_id": goal_id.hex(),
            **header,
            "duplicate": goal_id in self.seen_goal_ids,
            "points": len(trajectory.points),
            "joint_names": list(trajectory.joint_names),
            "previews_before": sorted({key for key, _, _ in before}),
            "preview_lead_ms": (written - before[-1][1]) / 1e6 if before else None,
            "previewed_plan_matches": previewed,
            "previewed_points": sum(len(t.joint_trajectory.points) for t in display.trajectory) if display else 0,
            "path_tolerance": {t.name: t.position for t in request.goal.path_tolerance},
            "goal_tolerance": {t.name: t.position for t in request.goal.goal_tolerance},
            "goal_time_tolerance": seconds(request.goal.goal_time_tolerance),
        }
        self.seen_goal_ids.add(goal_id)
        self.previews = [preview for preview in self.previews if preview[1] > written]
        self.last_goal_written = written
        accepted = reason is None
        self.send_goal_reply.write(
            m.SendGoalResponse(request.client_id, request.sequence_number, accepted, wall_stamp())
        )
        if not accepted:
            emit("rejected", reason=reason, **details)
            return
        order = [list(trajectory.joint_names).index(joint) for joint in self.joints]
        if self.goal is not None:
            self.end(CANCELED, SUCCESSFUL, "preempted by a new goal")
        self.goal = Goal(goal_id, request, order, self.args.speed)
        emit("accepted", duration=self.goal.times[-1], **details)
        self.publish_status()

    def on_get_result(self, request):
        self.pending_results.append(request)
        self.answer_results()

    def answer_results(self):
        waiting = []
        for request in self.pending_results:
            goal_id = bytes(request.goal_id.uuid)
            goal = next((g for g in self.ended if g.id == goal_id), None)
            known = goal is not None or (self.goal is not None and self.goal.id == goal_id)
            if goal is None and known:
                waiting.append(request)
                continue
            status, result = (goal.status, goal.result) if goal else (0, m.FollowJointTrajectoryResult())
            self.get_result_reply.write(
                m.GetResultResponse(request.client_id, request.sequence_number, status, result)
            )
            emit("result_sent", goal_id=goal_id.hex(), status=status, error_code=result.error_code)
        self.pending_results = waiting

    def on_cancel(self, request):
        goal_id = bytes(request.goal_info.goal_id.uuid)
        cancel_all = not any(goal_id) and request.goal_info.stamp.sec == 0
        canceling = []
        if self.goal is not None and (cancel_all or self.goal.id == goal_id):
            self.goal.status = CANCELING
            canceling.append(self.goal.info())
            self.publish_status()
            self.end(CANCELED, SUCCESSFUL, "cancelled on request")
        if canceling:
            code = ERROR_NONE
        elif any(g.id == goal_id for g in self.ended):
            code = ERROR_GOAL_TERMINATED
        else:
            code = ERROR_UNKNOWN_GOAL_ID
        self.cancel_reply.write(m.CancelGoalResponse(request.client_id, request.sequence_number, code, canceling))
        emit("cancel", goal_id=goal_id.hex(), return_code=code)

    # --- execution ------------------------------------------------------------------------

    def end(self, status, code, text):
        goal = self.goal
        goal.status = status
        goal.result = m.FollowJointTrajectoryResult(error_code=code, error_string=text)
        self.velocities = [0.0] * len(self.joints)
        self.ended = (self.ended + [goal])[-20:]
        self.goal = None
        name = {SUCCEEDED: "succeeded", CANCELED: "canceled", ABORTED: "aborted"}[status]
        positions = [round(p, 4) for p in self.positions]
        emit(name, goal_id=goal.id.hex(), error_code=code, error_string=text, positions=positions)
        self.publish_status()
        self.answer_results()

    def step(self):
        goal = self.goal
        if goal is None:
            return
        now, t = time.monotonic(), goal.elapsed()
        desired = goal.desired(t)
        before, dt = self.positions, max(now - self.stepped, 1e-6)
        lag = self.args.lag if t > 0.3 * goal.times[-1] else 0.0
        self.positions = [desired[0] + lag] + desired[1:]
        self.velocities = [(p - q) / dt for p, q in zip(self.positions, before)]
        self.stepped = now
        for name, actual, wanted in zip(self.joints, self.positions, desired):
            tolerance = goal.path_tolerance.get(name, 0.0)
            if tolerance > 0 and abs(actual - wanted) > tolerance:
                text = f"{name} left the path tolerance {tolerance} rad by {abs(actual - wanted):.3f} rad"
                self.end(ABORTED, PATH_TOLERANCE_VIOLATED, text)
                return
        if t >= goal.times[-1]:
            self.end(SUCCEEDED, SUCCESSFUL, "")

    def publish_feedback(self):
        goal = self.goal
        if goal is None:
            return
        t = goal.elapsed()
        desired = goal.desired(t)
        duration = m.Duration(sec=int(t), nanosec=int((t % 1) * 1e9))

        def point(positions):
            return m.JointTrajectoryPoint(positions=positions, time_from_start=duration)

        error = [d - a for d, a in zip(desired, self.positions)]
        kind = self.feedback_type.__dataclass_fields__["feedback"].type
        feedback = kind(
            header=m.Header(stamp=wall_stamp()),
            joint_names=self.joints,
            desired=point(desired),
            actual=point(list(self.positions)),
            error=point(error),
        )
        self.feedback.write(self.feedback_type(goal_id=m.UUID(uuid=list(goal.id)), feedback=feedback))

    def publish_status(self):
        goals = self.ended + ([self.goal] if self.goal else [])
        self.status.write(m.GoalStatusArray([m.GoalStatus(g.info(), g.status) for g in goals]))

    def publish_joint_state(self):
        header = m.Header(stamp=wall_stamp())
        self.joint_states.write(m.JointState(header, self.joints, list(self.positions), list(self.velocities), []))

    def take_previews(self):
        for key, reader in self.preview_readers.items():
            for sample in taken(reader):
                self.previews.append((key, sample.sample_info.source_timestamp, sample))
                if key == "display":
                    points = sum(len(t.joint_trajectory.points) for t in sample.trajectory)
                    emit("preview", topic=PREVIEWS[key], model_id=sample.model_id, points=points)
                else:
                    emit("preview", topic=PREVIEWS[key], frame_id=sample.header.frame_id, points=len(sample.poses))

    def run(self):
        emit("ready", joints=self.joints, controller=self.args.controller, feedback=self.args.feedback)
        next_state = next_feedback = time.monotonic()
        while True:
            if not self.preview_readers and time.monotonic() >= self.previewer_due:
                self.create_preview_readers()
            goals = taken(self.send_goal)
            # Previews written before a goal in hand have arrived by now; which came before
            # each goal is decided by the writers' source timestamps (one clock: sayshape's).
            self.take_previews()
            for request in goals:
                self.on_send_goal(request)
            for request in taken(self.cancel):
                self.on_cancel(request)
            for request in taken(self.get_result):
                self.on_get_result(request)
            self.step()
            now = time.monotonic()
            if now >= next_state:
                self.publish_joint_state()
                next_state = now + JOINT_STATE_PERIOD
            if now >= next_feedback:
                self.publish_feedback()
                next_feedback = now + FEEDBACK_PERIOD
            time.sleep(LOOP_PERIOD)


def taken(reader):
    """The samples `reader` has, less the notices that a writer left (InvalidSample)."""
    return [sample for sample in reader.take(N=10) if not isinstance(sample, InvalidSample)]


def display_matches(display, trajectory):
    """Whether the previewed plan is `trajectory`: same joints, same points (to 1e-9)."""
    if len(display.trajectory) != 1:
        return False
    shown = display.trajectory[0].joint_trajectory
    if list(shown.joint_names) != list(trajectory.joint_names) or len(shown.points) != len(trajectory.points):
        return False
    return all(
        seconds(a.time_from_start) == seconds(b.time_from_start)
        and all(abs(x - y) < 1e-9 for x, y in zip(a.positions, b.positions))
        for a, b in zip(shown.points, trajectory.points)
    )


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--domain", type=int, default=0)
    parser.add_argument("--controller", default="panda_arm_controller")
    parser.add_argument("--joint-prefix", default="panda_")
    parser.add_argument("--speed", type=float, default=1.0, help="trajectory seconds per wall second")
    parser.add_argument("--feedback", choices=["4", "6.3"], default="4", help="control_msgs feedback layout")
    parser.add_argument("--lag", type=float, default=0.0, help="joint 1 tracking error after 30%% (rad)")
    parser.add_argument("--extra-joint", action="append", default=[], help="a joint beyond the seven arm joints")
    parser.add_argument(
        "--previewer-delay", type=float, default=0.0, help="seconds after start before the preview readers exist"
    )
    Controller(parser.parse_args()).run()


if __name__ == "__main__":
    sys.exit(main())
