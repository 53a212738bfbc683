"""bin/cpop tournament (tools/tournament.py): the counting, the resumable
match file, and the same matches played by the local pool and by Ray."""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

TOP = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(TOP / "tools"))

import tournament  # noqa: E402
from tournament import MatchSpec, parse_seeds, read_done, summary_table, wilson_interval  # noqa: E402


def test_the_wilson_interval_of_known_proportions():
    low, high = wilson_interval(14, 20)
    assert (round(low, 3), round(high, 3)) == (0.481, 0.855)
    assert wilson_interval(0, 10) == (0.0, pytest.approx(0.2775, abs=1e-4))
    assert wilson_interval(10, 10)[1] == pytest.approx(1.0)
    assert wilson_interval(0, 0) == (0.0, 1.0)


def test_seed_lists_and_their_errors():
    assert parse_seeds("1-4") == [1, 2, 3, 4]
    assert parse_seeds("3,1-2,2") == [3, 1, 2]
    with pytest.raises(argparse.ArgumentTypeError, match="'5-1' is an empty range"):
        parse_seeds("5-1")
    with pytest.raises(argparse.ArgumentTypeError, match="'x' is not N or N-M"):
        parse_seeds("1,x")


def record(seed: int, side: str, a_goals: int, b_goals: int) -> dict:
    spec = MatchSpec(seed, side, "deliberative", "reactive", 60.0, ())
    blue, yellow = (a_goals, b_goals) if side == "blue" else (b_goals, a_goals)
    return tournament.match_record(spec, {"score": {"blue": blue, "yellow": yellow},
                                          "events": [], "frames": 3601, "wall_time_s": 6.0,
                                          "teams": {"blue": {"timeouts": 0}}})


def test_the_table_counts_per_colour_of_team_a():
    records = [record(1, "blue", 2, 0), record(1, "yellow", 1, 1), record(2, "blue", 0, 3),
               record(2, "yellow", 4, 1)]
    table = summary_table("deliberative", "reactive", records).splitlines()
    assert table[0] == "deliberative (A) v reactive (B): 4 matches"
    blue, yellow, total = (line.split() for line in table[2:])
    assert blue[:5] == ["blue", "2", "1-0-1", "2:3", "50.0%"]
    assert yellow[:5] == ["yellow", "2", "1-1-0", "5:2", "50.0%"]
    assert total[:5] == ["total", "4", "2-1-1", "7:5", "50.0%"]
    assert " ".join(total[5:]) == "[15.0, 85.0]"


def test_a_match_file_of_another_tournament_is_refused(tmp_path):
    out = tmp_path / "matches.jsonl"
    out.write_text(json.dumps(record(1, "blue", 1, 0)) + "\n")
    same = [MatchSpec(1, "blue", "deliberative", "reactive", 60.0, ())]
    assert list(read_done(out, same)) == [(1, "blue")]
    other = [MatchSpec(1, "blue", "deliberative", "reactive", 30.0, ())]
    with pytest.raises(ValueError, match=r"matches.jsonl:1: a match of another tournament"):
        read_done(out, other)
    out.write_text("{not json\n")
    with pytest.raises(ValueError, match=r"matches.jsonl:1: not a tournament match line"):
        read_done(out, same)


def run_tournament(*argv: str) -> subprocess.CompletedProcess[str]:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run([str(TOP / "bin" / "cpop"), "tournament", *argv], cwd=TOP, env=env,
                          capture_output=True, text=True, timeout=300)


def played(path: Path) -> dict:
    """What lockstep makes identical: score, goals with their times, frames."""
    lines = [json.loads(line) for line in path.read_text().splitlines()]
    return {(r["seed"], r["a_side"]): (r["score"], r["goals"], r["frames"]) for r in lines}


def test_the_local_pool_and_ray_play_the_same_matches(tmp_path):
    # deliberative against idle scores within 8 s, so the goals are compared too.
    common = ["--blue", "deliberative", "--yellow", "idle", "--seeds", "1-2", "--both-colours",
              "--duration", "8", "--jobs", "2"]
    local = tmp_path / "local.jsonl"
    first = run_tournament(*common, "--out", str(local), "--plot", str(tmp_path / "run.png"))
    assert first.returncode == 0, first.stderr
    assert "4/4 matches" in first.stderr
    assert (tmp_path / "run.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    local_matches = played(local)
    assert len(local_matches) == 4
    assert sum(len(goals) for _, goals, _ in local_matches.values()) > 0

    # Resumable: a rerun plays only the match whose line is missing.
    lines = local.read_text().splitlines()
    local.write_text("\n".join(lines[:3]) + "\n")
    again = run_tournament(*common, "--out", str(local))
    assert again.returncode == 0, again.stderr
    assert "3/4 matches" in again.stderr and "4/4 matches" in again.stderr
    assert len(local.read_text().splitlines()) == 4
    assert played(local) == local_matches
    assert "total" in again.stdout.splitlines()[-2]

    remote = tmp_path / "ray.jsonl"
    on_ray = run_tournament(*common, "--ray", "local", "--out", str(remote))
    assert on_ray.returncode == 0, on_ray.stderr
    assert played(remote) == local_matches, (local.read_text(), remote.read_text())
