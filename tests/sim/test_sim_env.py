"""The Gymnasium environment cpop/Soccer-v0."""

from __future__ import annotations

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import soccersim.env  # noqa: F401  (registers cpop/Soccer-v0)
from soccersim.env import GOAL_REWARD, SoccerEnv


@pytest.mark.parametrize("options", [{}, {"control": "team", "league": "small"}],
                         ids=["robot", "team-small"])
def test_the_env_passes_check_env(options):
    env = gymnasium.make("cpop/Soccer-v0", render_mode="rgb_array", **options)
    check_env(env.unwrapped)
    env.close()


def test_spaces_follow_the_control_mode():
    one = SoccerEnv()
    assert one.action_space.shape == (2,) and one.observation_space.shape == (74,)
    team = SoccerEnv(control="team", league="small")
    assert team.action_space.shape == (6,) and team.observation_space.shape == (46,)


def test_reset_with_a_seed_is_reproducible_and_steps_are_deterministic():
    env = SoccerEnv()
    first, _ = env.reset(seed=11)
    trail = [env.step(np.array([0.8, 0.6], np.float32))[0] for _ in range(30)]
    again, _ = env.reset(seed=11)
    trail_again = [env.step(np.array([0.8, 0.6], np.float32))[0] for _ in range(30)]
    assert np.array_equal(first, again)
    assert all(np.array_equal(a, b) for a, b in zip(trail, trail_again))
    other, _ = env.reset(seed=12)
    assert not np.array_equal(first, other)


def test_the_action_drives_the_controlled_robot():
    env = SoccerEnv(opponent="idle")
    env.reset(seed=0)
    for _ in range(40):
        obs, *_ = env.step(np.array([1.0, 1.0], np.float32))
    # blue robot 0's vx / vmax is at offset 4 + 4
    assert obs[8] == pytest.approx(1.0, abs=0.05)


def test_a_goal_terminates_with_the_goal_reward():
    env = SoccerEnv(opponent="idle")
    env.reset(seed=0)
    world = env.unwrapped.match.world
    world.place_ball(env.field.half_length_m - 0.05, 0.0)
    world.ball.velocity = (1.0, 0.0)
    world.sync()
    total = 0.0
    for _ in range(30):
        _, reward, terminated, truncated, info = env.step(np.zeros(2, np.float32))
        total += reward
        if terminated:
            break
    assert terminated and not truncated
    assert info["score"] == {"blue": 1, "yellow": 0}
    assert reward > GOAL_REWARD - 1.0


def test_the_episode_is_truncated_at_its_time_limit():
    env = SoccerEnv(opponent="idle", episode_s=0.5)
    env.reset(seed=0)
    for step in range(30):
        _, _, terminated, truncated, _ = env.step(np.zeros(2, np.float32))
        assert not terminated
        assert truncated == (step == 29)


def test_rgb_array_rendering_and_bad_actions():
    env = SoccerEnv(render_mode="rgb_array")
    env.reset(seed=0)
    picture = env.render()
    assert picture.dtype == np.uint8 and picture.ndim == 3 and picture.shape[2] == 3
    assert picture.std() > 10                   # a field, not a blank
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0], np.float32))
    with pytest.raises(ValueError, match="2 finite numbers"):
        env.step(np.zeros(3, np.float32))
    with pytest.raises(ValueError, match="control"):
        SoccerEnv(control="goalie")
