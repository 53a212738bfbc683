"""The built-in teams, `idle` and `chase`, and the ZeroMQ client that lets
any of them play through the protocol like an outside team would.

A policy is a pure function of the frame (the protocol's frame as a dict),
the side it plays, and the field; it returns wheel speeds (robot id, left
m/s, right m/s). The Gymnasium environment and the benchmarks call a policy
in-process; `python -m soccersim team` wraps it in `TeamClient`, and
`serve --blue chase` starts that client as a subprocess, so a whole match
runs with no Prolog.
"""

from __future__ import annotations

import json
import logging
import math
from typing import Any, Callable

import zmq

from .field import PROTOCOL_VERSION, Field
from .protocol import MAX_MESSAGE_BYTES

log = logging.getLogger(__name__)

Wheels = list[tuple[int, float, float]]
Policy = Callable[[dict[str, Any], str, Field], Wheels]

# How far behind the ball (on the line from the goal it attacks) a chasing
# robot aims, so that it arrives pushing the ball towards that goal.
CHASE_BEHIND_M = 0.06
CHASE_TURN_GAIN = 6.0


def idle(frame: dict[str, Any], side: str, field: Field) -> Wheels:
    """Every robot stands still."""
    return [(robot_id, 0.0, 0.0) for robot_id in range(field.robots_per_team)]


def chase(frame: dict[str, Any], side: str, field: Field) -> Wheels:
    """Every robot drives at the ball, from behind it as seen from the goal it
    attacks, front or back first, whichever needs the smaller turn (a cube
    robot drives as well backwards)."""
    ball = frame["ball"]
    goal_x = field.half_length_m if side == "blue" else -field.half_length_m
    to_goal = math.atan2(-ball["y"], goal_x - ball["x"])
    aim_x = ball["x"] - CHASE_BEHIND_M * math.cos(to_goal)
    aim_y = ball["y"] - CHASE_BEHIND_M * math.sin(to_goal)
    vmax = field.max_wheel_speed_mps
    half_track = field.wheel_track_m / 2.0
    wheels = []
    for robot in frame["robots"]:
        if robot["team"] != side:
            continue
        dx, dy = aim_x - robot["x"], aim_y - robot["y"]
        error = math.remainder(math.atan2(dy, dx) - robot["theta"], 2.0 * math.pi)
        direction = 1.0
        if abs(error) > math.pi / 2.0:
            direction = -1.0
            error = math.remainder(error + math.pi, 2.0 * math.pi)
        speed = direction * vmax * max(0.0, math.cos(error)) * min(1.0, 4.0 * math.hypot(dx, dy))
        turn = CHASE_TURN_GAIN * error
        left, right = speed - turn * half_track, speed + turn * half_track
        scale = max(1.0, abs(left) / vmax, abs(right) / vmax)
        wheels.append((robot["id"], left / scale, right / scale))
    return wheels


POLICIES: dict[str, Policy] = {"idle": idle, "chase": chase}


def command_message(seq: int, wheels: Wheels) -> dict[str, Any]:
    """The protocol's `command` for a policy's wheel speeds."""
    return {"type": "command", "seq": seq,
            "wheels": [{"id": i, "left": left, "right": right} for i, left, right in wheels]}


class TeamClient:
    """A team that plays a policy over ZeroMQ until the match ends."""

    def __init__(self, endpoint: str, side: str, policy: Policy, name: str,
                 context: zmq.Context | None = None) -> None:
        self.endpoint = endpoint
        self.side = side
        self.policy = policy
        self.name = name
        self.context = context or zmq.Context.instance()
        self.field: Field | None = None
        self.frames = 0
        self.errors: list[dict[str, Any]] = []

    def run(self, welcome_timeout_s: float = 10.0, frame_timeout_s: float = 30.0) -> int:
        """Play; return the number of frames answered. Ends on the `end` frame,
        or when the simulator has said nothing for frame_timeout_s."""
        socket = self.context.socket(zmq.DEALER)
        socket.setsockopt(zmq.LINGER, 200)
        socket.setsockopt(zmq.MAXMSGSIZE, 4 * MAX_MESSAGE_BYTES)
        socket.connect(self.endpoint)
        try:
            socket.send(json.dumps({"type": "hello", "side": self.side, "name": self.name,
                                    "protocol": PROTOCOL_VERSION}).encode())
            timeout_s = welcome_timeout_s
            while True:
                if not socket.poll(int(timeout_s * 1000)):
                    log.warning("%s %s: the simulator is silent, leaving", self.side, self.name)
                    break
                message = json.loads(socket.recv())
                kind = message.get("type")
                if kind == "welcome":
                    self.field = Field(**message["field"])
                    timeout_s = frame_timeout_s
                elif kind == "error":
                    log.warning("%s %s: simulator says %s", self.side, self.name, message)
                    self.errors.append(message)
                    if message.get("code") == "side_taken":
                        break
                elif kind == "frame" and self.field is not None:
                    if message["play_mode"] == "end":
                        break
                    wheels = self.policy(message, self.side, self.field)
                    socket.send(json.dumps(command_message(message["seq"], wheels)).encode())
                    self.frames += 1
        finally:
            socket.close()
        return self.frames
