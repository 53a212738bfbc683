"""Physics: differential drive with traction, walls that hold, a rolling ball."""

from __future__ import annotations

import math
import random

import numpy as np
import pytest

from soccersim import field as fira
from soccersim.field import MIDDLE, SMALL, field_for
from soccersim.physics import MAX_BALL_SPEED_MPS as MAX_BALL_SPEED, World

TRACK = MIDDLE.wheel_track_m


def lone_robot_world(field=MIDDLE) -> World:
    """Robot 0 at the centre facing +x; everyone else and the ball parked in a
    row along the far wall, out of its way."""
    world = World(field)
    world.place_robot(0, -0.3, 0.0, 0.0)
    for i in range(1, world.n_robots):
        world.place_robot(i, -0.9 + 0.12 * i, -field.half_width_m + 0.06, 0.0)
    world.place_ball(0.8, field.half_width_m - 0.05)
    world.sync()
    return world


def speed(world: World, robot: int) -> float:
    return math.hypot(world.state[robot, 3], world.state[robot, 4])


@pytest.mark.parametrize("wheel_mps", [0.3, 0.8, 1.2, -0.6])
def test_equal_wheel_speeds_drive_straight_at_that_speed(wheel_mps):
    world = lone_robot_world()
    world.set_wheels(0, wheel_mps, wheel_mps)
    for _ in range(30):                      # half a second to accelerate
        world.step()
    x0, y0 = world.state[0, 0:2]
    for _ in range(20):
        world.step()
        assert speed(world, 0) == pytest.approx(abs(wheel_mps), rel=0.05)
    x1, y1 = world.state[0, 0:2]
    travelled_m = x1 - x0
    assert travelled_m == pytest.approx(wheel_mps * 20 * MIDDLE.dt_s, rel=0.05)
    assert abs(y1 - y0) < 0.002                 # straight: no sideways drift
    assert abs(world.state[0, 2]) < 0.01        # and no turn


@pytest.mark.parametrize("wheel_mps", [0.2, 0.6, 1.2])
def test_opposite_wheel_speeds_spin_in_place(wheel_mps):
    world = lone_robot_world()
    world.set_wheels(0, -wheel_mps, wheel_mps)
    for _ in range(30):
        world.step()
    omega_expected = 2 * wheel_mps / TRACK
    for _ in range(20):
        world.step()
        assert world.state[0, 5] == pytest.approx(omega_expected, rel=0.05)
    assert math.hypot(world.state[0, 0] + 0.3, world.state[0, 1]) < 0.005


def test_an_arc_turns_at_the_commanded_rate_and_speed():
    world = lone_robot_world()
    world.set_wheels(0, 0.4, 0.6)
    for _ in range(30):
        world.step()
    assert world.state[0, 5] == pytest.approx(0.2 / TRACK, rel=0.05)
    assert speed(world, 0) == pytest.approx(0.5, rel=0.05)


def test_wheel_speeds_are_clamped_to_the_limit():
    world = lone_robot_world()
    world.set_wheels(0, 5.0, 5.0)
    for _ in range(40):
        world.step()
    assert speed(world, 0) == pytest.approx(MIDDLE.max_wheel_speed_mps, rel=0.02)
    slow = lone_robot_world(field_for("middle", max_wheel_speed_mps=0.5))
    slow.set_wheels(0, 1.2, 1.2)
    for _ in range(40):
        slow.step()
    assert speed(slow, 0) == pytest.approx(0.5, rel=0.02)


def test_traction_limits_acceleration_and_pushing():
    world = lone_robot_world()
    world.set_wheels(0, 1.2, 1.2)
    world.step()
    # mu g = 9.81 m/s^2 at most: under 0.17 m/s after one frame, not 1.2.
    assert 0.05 < speed(world, 0) < 0.2
    # Head on, two robots pushing each other at full wheel speed stall.
    pair = lone_robot_world()
    pair.place_robot(1, -0.3 + 0.08, 0.0, math.pi)
    pair.sync()
    pair.set_wheels(0, 1.2, 1.2)
    pair.set_wheels(1, 1.2, 1.2)
    for _ in range(60):
        pair.step()
    assert speed(pair, 0) < 0.05 and speed(pair, 1) < 0.05


def test_ball_rolls_to_a_stop_under_coulomb_and_viscous_friction():
    world = lone_robot_world()
    world.place_ball(-0.9, 0.3)
    world.ball.velocity = (1.0, 0.0)
    world.sync()
    xs = []
    for _ in range(60 * 4):
        world.step()
        xs.append(world.state[-1, 0])
    ball = world.state[world.n_robots]
    assert math.hypot(ball[3], ball[4]) < 1e-3          # stopped
    assert all(b >= a - 1e-12 for a, b in zip(xs, xs[1:]))   # never rolls back
    # dv/dt = -a - k v: stops after ln(1 + k v0 / a) / k, having gone
    # (v0 - a t_stop) / k.
    a_mps2, k = fira.BALL_ROLLING_DECEL_MPS2, -math.log(fira.VELOCITY_KEPT_PER_S)
    t_stop_s = math.log(1 + k * 1.0 / a_mps2) / k
    expected_m = (1.0 - a_mps2 * t_stop_s) / k
    assert ball[0] + 0.9 == pytest.approx(expected_m, rel=0.05)


def test_ball_bounces_off_walls():
    wall = lone_robot_world()
    wall.place_ball(0.8, 0.5)
    wall.ball.velocity = (0.0, 2.0)
    wall.sync()
    for _ in range(30):
        wall.step()
    ball = wall.state[wall.n_robots]
    assert ball[4] < -0.5                                      # came back
    assert ball[1] < MIDDLE.half_width_m - MIDDLE.ball_radius_m + 1e-3


def inside_field(field, x, y, margin_m):
    """Is a point inside the field walls (goal boxes included), by margin_m?"""
    hl, hw = field.half_length_m, field.half_width_m
    if abs(y) > hw - margin_m:
        return False
    if abs(x) <= hl - margin_m:
        # corner triangles: |x| + |y| <= hl + hw - corner, less the margin
        return abs(x) + abs(y) <= hl + hw - field.corner_m - margin_m * math.sqrt(2) + 1e-9
    return abs(y) <= field.goal_width_m / 2 - margin_m and abs(x) <= hl + field.goal_depth_m - margin_m


@pytest.mark.parametrize("field", [MIDDLE, SMALL], ids=["middle", "small"])
def test_robots_at_full_speed_against_the_walls_stay_inside(field):
    world = World(field)
    rng = random.Random(4)
    n = world.n_robots
    for i in range(n):
        world.place_robot(i, rng.uniform(-0.5, 0.5), rng.uniform(-0.4, 0.4), rng.uniform(-3, 3))
    world.sync()
    vmax = field.max_wheel_speed_mps
    # Half a robot minus a little solver slop, which pymunk allows on contact.
    robot_margin_m = field.robot_size_m / 2 * 0.9 - 0.005
    ball_margin_m = 0.0        # centre inside the walls: see the next test
    steps = 10_000 if field is MIDDLE else 3_000
    for step in range(steps):
        if step % 300 == 0:
            for i in range(n):
                # mostly flat out straight, sometimes hard arcs and reverse
                kind = rng.random()
                if kind < 0.6:
                    world.set_wheels(i, vmax, vmax)
                elif kind < 0.8:
                    world.set_wheels(i, -vmax, -vmax)
                else:
                    world.set_wheels(i, vmax, rng.uniform(-vmax, vmax))
        world.step()
        state = world.state
        assert np.isfinite(state).all()
        for i in range(n):
            # the corner check is for the body centre, which a robot can
            # bring to within its half-diagonal of the corner wall
            assert inside_field(field, state[i, 0], state[i, 1], 0.0), (step, i, state[i])
            assert abs(state[i, 1]) <= field.half_width_m - robot_margin_m, (step, i)
        bx, by = state[n, 0:2]
        assert inside_field(field, bx, by, ball_margin_m), (step, state[n])
    assert world.nan_recoveries == 0


def test_a_ball_at_top_speed_never_leaves_the_field():
    # Fired at the cap from a ring of points in every direction: at walls,
    # corners, goal posts and the robots standing in its way. It may sink
    # into a wall by one substep of travel (at most its radius, by the
    # substep rule), so its centre never crosses a wall face.
    world = World(MIDDLE)
    for i in range(world.n_robots):
        world.place_robot(i, -0.8 + 0.18 * i, 0.35 * (-1) ** i, 0.3 * i)
    margin_m = 0.0
    for k in range(96):
        angle = 2 * math.pi * k / 96
        world.place_ball(0.3 * math.cos(3 * angle), 0.25 * math.sin(5 * angle))
        world.ball.velocity = (MAX_BALL_SPEED * math.cos(angle), MAX_BALL_SPEED * math.sin(angle))
        world.sync()
        for step in range(90):
            world.step()
            bx, by = world.state[world.n_robots, 0:2]
            assert inside_field(MIDDLE, bx, by, margin_m), (k, step, bx, by)
    assert world.nan_recoveries == 0


def test_a_non_finite_state_never_reaches_a_frame():
    import json

    from soccersim.match import Match

    match = Match(MIDDLE, match_s=60.0)
    for _ in range(10):
        match.step()
    before = match.world.state.copy()
    match.world.ball.velocity = (float("nan"), 0.0)      # as a solver blow-up would
    match.world.sync()
    match.step()
    assert match.world.nan_recoveries == 1
    assert np.isfinite(match.world.state).all()
    # back at the last good poses, at rest
    assert np.array_equal(match.world.state[:, 0:3], before[:, 0:3])
    assert not match.world.state[:, 3:6].any()

    def no_constants(name):
        raise AssertionError(f"{name} in a frame")

    frame = json.loads(match.frame_json(), parse_constant=no_constants)
    assert frame["ball"]["vx"] == 0.0
    for _ in range(30):                                    # and play goes on
        match.step()
    assert match.world.nan_recoveries == 1
