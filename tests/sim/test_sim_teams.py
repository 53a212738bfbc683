"""The built-in team client as the server's thread plays it over inproc://:
it answers the newest frame sent, reads older ones without answering, and
leaves on the end frame or when its side is taken."""

from __future__ import annotations

import itertools
import json

import pytest
import zmq

from soccersim.field import MIDDLE
from soccersim.match import Match
from soccersim.teams import TeamClient, chase

# Each fixture's endpoint is new: a closed socket's inproc:// name is
# released by libzmq's reaper thread some time after close(), and a new
# socket at the same address (id()) could find it still bound.
ENDPOINTS = itertools.count()


@pytest.fixture
def router():
    """A ROUTER on an inproc:// endpoint of the shared context, and the
    clients made on it; all closed at teardown."""
    context = zmq.Context.instance()
    socket = context.socket(zmq.ROUTER)
    socket.setsockopt(zmq.LINGER, 0)
    endpoint = f"inproc://test-teams-{next(ENDPOINTS)}"
    socket.bind(endpoint)
    clients: list[TeamClient] = []

    def client(side: str) -> tuple[TeamClient, bytes]:
        team = TeamClient(endpoint, side, chase, "chase", context=context)
        team.join()
        clients.append(team)
        identity, hello = socket.recv_multipart()
        assert json.loads(hello) == {"type": "hello", "side": side, "name": "chase",
                                     "protocol": 1}
        return team, identity

    yield socket, client
    for team in clients:
        team.close()
    socket.close()


def send(router: zmq.Socket, identity: bytes, message: dict | str) -> None:
    text = message if isinstance(message, str) else json.dumps(message)
    router.send_multipart([identity, text.encode()])


def frames_of_a_match(count: int) -> list[str]:
    match = Match(MIDDLE, seed=2)
    frames = [match.frame_json()]
    for _ in range(count - 1):
        match.step()
        frames.append(match.frame_json())
    return frames


def test_it_answers_the_newest_frame_only(router):
    socket, client = router
    team, identity = client("yellow")
    frames = frames_of_a_match(3)
    send(socket, identity, {"type": "welcome", "side": "yellow", "mode": "lockstep",
                            "field": MIDDLE.to_json()})
    for frame in frames:
        send(socket, identity, frame)
    team.play_queued(2)
    assert socket.poll(1000)
    answer = json.loads(socket.recv_multipart()[1])
    newest = json.loads(frames[2])
    expected = chase(newest, "yellow", MIDDLE)
    assert answer["type"] == "command" and answer["seq"] == 2
    assert [(w["id"], w["left"], w["right"]) for w in answer["wheels"]] == expected
    assert not socket.poll(50)              # frames 0 and 1 were not answered
    assert team.frames == 1
    team.play_queued(2)                     # nothing queued: returns, sends nothing
    assert not socket.poll(50) and not team.done


def test_it_waits_for_the_welcome_before_answering(router):
    socket, client = router
    team, identity = client("blue")
    send(socket, identity, frames_of_a_match(1)[0])
    team.play_queued(0)
    assert not socket.poll(50)              # no field yet: no policy to play
    assert team.frames == 0


def test_it_leaves_on_the_end_frame_and_when_its_side_is_taken(router):
    socket, client = router
    ending, identity = client("blue")
    send(socket, identity, {"type": "welcome", "side": "blue", "mode": "lockstep",
                            "field": MIDDLE.to_json()})
    last = json.loads(frames_of_a_match(1)[0])
    last["play_mode"] = "end"
    send(socket, identity, last)
    ending.play_queued(0)
    assert ending.done and ending.socket is None and not socket.poll(50)
    refused, identity = client("blue")
    send(socket, identity, {"type": "error", "code": "side_taken", "reason": "held"})
    refused.play_queued(0)
    assert refused.done and refused.errors[0]["code"] == "side_taken"
