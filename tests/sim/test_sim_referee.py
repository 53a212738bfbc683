"""The referee: goals, place kicks, free balls, halves and the end."""

from __future__ import annotations

import math

import pytest

from soccersim.field import MIDDLE, SMALL
from soccersim.match import Match


def events_of(match: Match, kind: str) -> list[dict]:
    return [e for e in match.referee.history if e["type"] == kind]


def push_ball(match: Match, x_m: float, y_m: float, vx: float, vy: float = 0.0) -> None:
    match.world.place_ball(x_m, y_m)
    match.world.ball.velocity = (vx, vy)
    match.world.sync()


def robots_in_own_halves(match: Match) -> bool:
    n = match.field.robots_per_team
    xs = match.world.state[:2 * n, 0]
    return all(x < 0 for x in xs[:n]) and all(x > 0 for x in xs[n:])


def test_the_match_starts_with_a_blue_place_kick():
    match = Match(MIDDLE, match_s=20.0, seed=3)
    frame = match.frame()
    assert frame["play_mode"] == "kickoff" and frame["kickoff_team"] == "blue"
    assert frame["events"] == [{"type": "kickoff", "team": "blue", "t": 0.0}]
    assert robots_in_own_halves(match)
    # the defending team keeps outside the centre circle
    for robot in frame["robots"]:
        if robot["team"] == "yellow":
            assert math.hypot(robot["x"], robot["y"]) > MIDDLE.center_circle_radius_m


@pytest.mark.parametrize("field", [MIDDLE, SMALL], ids=["middle", "small"])
@pytest.mark.parametrize("scorer", ["blue", "yellow"])
def test_a_ball_over_the_goal_line_scores_once_then_a_place_kick(field, scorer):
    match = Match(field, match_s=60.0, seed=1)
    for _ in range(70):                         # past the kick-off
        match.step()
    assert match.referee.play_mode == "play"
    sign = 1.0 if scorer == "blue" else -1.0
    push_ball(match, sign * (field.half_length_m - 0.1), 0.05, sign * 1.0)
    conceding = "yellow" if scorer == "blue" else "blue"
    goal_frames = []
    for _ in range(120):
        match.step()
        frame = match.frame()
        if any(e["type"] == "goal" for e in frame["events"]):
            goal_frames.append(frame)
    assert len(goal_frames) == 1
    frame = goal_frames[0]
    assert frame["score"] == {scorer: 1, conceding: 0}
    assert [e["type"] for e in frame["events"]] == ["goal", "kickoff"]
    assert frame["events"][0]["team"] == scorer
    assert frame["events"][1]["team"] == conceding
    assert frame["play_mode"] == "kickoff" and frame["kickoff_team"] == conceding
    assert (frame["ball"]["x"], frame["ball"]["y"]) == (0.0, 0.0)
    assert robots_in_own_halves(match)
    assert len(events_of(match, "goal")) == 1


def test_a_ball_on_the_line_is_not_yet_a_goal():
    match = Match(MIDDLE, match_s=60.0)
    for _ in range(70):
        match.step()
    # Half over the line and at rest: not wholly across.
    push_ball(match, MIDDLE.half_length_m + 0.01, 0.0, 0.0)
    for _ in range(30):
        match.step()
    assert match.referee.score == {"blue": 0, "yellow": 0}


def test_kickoff_ends_when_the_ball_moves_or_after_one_second():
    match = Match(MIDDLE, match_s=60.0)
    for _ in range(59):
        match.step()
    assert match.referee.play_mode == "kickoff"
    match.step()                                 # t = 1 s
    assert match.referee.play_mode == "play" and match.referee.kickoff_team is None
    touched = Match(MIDDLE, match_s=60.0)
    touched.step()
    push_ball(touched, 0.0, 0.0, 0.5)
    touched.step()                               # 8 mm: not yet a touch
    assert touched.referee.play_mode == "kickoff"
    touched.step()                               # 16 mm: over the 1 cm
    assert touched.referee.play_mode == "play"


def test_free_ball_after_ten_seconds_of_stall():
    match = Match(MIDDLE, match_s=60.0, seed=2)
    match.step()
    push_ball(match, 0.7, -0.6, 0.0)             # a quiet spot, nobody near
    match.step()
    start_s = match.t_s
    while match.t_s < start_s + 9.9:
        match.step()
        assert not events_of(match, "free_ball")
    for _ in range(12):
        match.step()
    free = events_of(match, "free_ball")
    assert len(free) == 1
    assert free[0]["t"] == pytest.approx(start_s + 10.0, abs=MIDDLE.dt_s * 1.01)
    # the free-ball spot of that quarter, the nearest robot of each side
    # 0.2 m from it on its own goal's side
    frames_since = match.t_s - free[0]["t"]
    assert frames_since < 0.25
    ball = match.world.state[-1]
    assert (ball[0], ball[1]) == pytest.approx((0.55, -0.45), abs=0.01)
    robots = match.world.state[:-1]
    dist = [math.hypot(r[0] - ball[0], r[1] - ball[1]) for r in robots]
    n = MIDDLE.robots_per_team
    assert min(dist[:n]) == pytest.approx(0.2, abs=0.01)
    assert min(dist[n:]) == pytest.approx(0.2, abs=0.01)


def test_a_moving_ball_is_never_a_free_ball():
    match = Match(MIDDLE, match_s=60.0)
    for k in range(60 * 14):
        if k % 120 == 0:            # a nudge every 2 s keeps the ball rolling
            push_ball(match, 0.3 if k % 240 else -0.3, 0.5, 0.3 if k % 240 else -0.3)
        match.step()
    assert not events_of(match, "free_ball")


def test_halves_and_the_end_of_the_match():
    match = Match(MIDDLE, match_s=4.0, seed=5)
    modes = {}
    while not match.over:
        match.step()
        frame = match.frame()
        modes[frame["seq"]] = (frame["play_mode"], frame["half"],
                               [e["type"] for e in frame["events"]])
    assert modes[119][1] == 1
    assert modes[120] == ("half_time", 1, ["half_time"])
    assert modes[121] == ("kickoff", 2, ["kickoff"])
    assert match.frame()["seq"] == 240
    assert modes[240] == ("end", 2, ["end"])
    assert events_of(match, "kickoff")[1]["team"] == "yellow"
    assert events_of(match, "end")[0]["score"] == {"blue": 0, "yellow": 0}
    assert len([m for m in modes.values() if m[0] == "half_time"]) == 1
    with pytest.raises(RuntimeError, match="over"):
        match.step()


def test_a_silent_side_is_stopped_after_half_a_second():
    match = Match(MIDDLE, match_s=60.0)
    match.set_wheels("blue", [(0, 0.5, 0.5)])
    for _ in range(30):                          # 0.5 s of driving
        match.step()
    assert match.world.state[0, 3] > 0.3
    match.step()                                 # then 0.5 s without a word
    for _ in range(30):
        match.step()
    assert abs(match.world.state[0, 3]) < 1e-6
