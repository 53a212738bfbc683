"""Matches benchmark: the deliberative team against every baseline.

Plays, through `bin/cpop match` (the simulator and the Prolog team
processes, lockstep, synchronous teams, no recording, the simulator's
default rules), every series of SERIES over SEEDS in both colours, at
each match length of DURATIONS:

    deliberative vs reactive  (Rakiduam 2007's rules)
    deliberative vs simple    (cpop's own simple reactive team)
    deliberative vs chase     (the simulator's built-in chaser)
    reactive vs simple

For each series and length it prints W-D-L and goals of the series'
first team per colour and in all, and per team the share of the field
players' robot-frames driven by executed plans (the team statistics'
`field_players.share`; `-` for a built-in team). Then the deliberative
planners' cycle time and the frame-to-command latency: synchronous over
the first series, and of one real-time match with asynchronous teams,
the controller threads time-shared and then SCHED_FIFO
(--controller-realtime 10).

A benchmark, not a test: bench/README.md records its figures. The
environment variables:

    CPOP_BENCH_MATCHES      seeds per colour (default 20)
    CPOP_BENCH_FIRST_SEED   the first seed (default 1): seeds FIRST_SEED ..
                            FIRST_SEED + MATCHES - 1
    CPOP_BENCH_DURATIONS    match lengths in sim seconds, comma-separated
                            (default 60,120)
    CPOP_BENCH_SERIES       which series, comma-separated first-second
                            names (default the four above)
    CPOP_BENCH_JOBS         matches played at once on the tournament's pool
                            (tools/tournament.py; default 1). A lockstep
                            match with synchronous teams depends on its
                            seed alone, so only the timings change with it
                            (they are then of a loaded machine).
    CPOP_BENCH_LATENCY      0 skips the real-time latency matches

The team was tuned on seeds 101..110 (bench/results/team.md); the
default seeds 1..20 are held out.
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

TOP = Path(__file__).resolve().parent.parent
CPOP = TOP / "bin" / "cpop"
sys.path.insert(0, str(TOP / "tools"))
import tournament  # noqa: E402  (the tournament's match pool and JSON lines)

DEFAULT_SERIES = "deliberative-reactive,deliberative-simple,deliberative-chase,reactive-simple"


@dataclass
class Tally(tournament.Tally):
    """The tournament's W-D-L and goals of a series' first team, and the
    field players' robot-frames of each team: (executed, all)."""
    first_frames: list[int] = field(default_factory=lambda: [0, 0])
    second_frames: list[int] = field(default_factory=lambda: [0, 0])

    def merge(self, other: "Tally") -> "Tally":
        t = Tally(self.wins + other.wins, self.draws + other.draws,
                  self.losses + other.losses, self.goals_for + other.goals_for,
                  self.goals_against + other.goals_against)
        t.first_frames = [a + b for a, b in zip(self.first_frames, other.first_frames)]
        t.second_frames = [a + b for a, b in zip(self.second_frames, other.second_frames)]
        return t


@dataclass
class Timings:
    speedups: list[float] = field(default_factory=list)
    cycle_p50_ms: list[float] = field(default_factory=list)
    cycle_p99_ms: list[float] = field(default_factory=list)
    latency_p50_ms: list[float] = field(default_factory=list)
    latency_p99_ms: list[float] = field(default_factory=list)


def play(blue: str, yellow: str, seed: int, duration_s: float, sync: bool,
         extra: tuple[str, ...] = ()) -> dict:
    """One match through bin/cpop; its merged result file."""
    with tempfile.TemporaryDirectory() as tmp:
        result = Path(tmp) / "result.json"
        mode = "--sync" if sync else "--async"
        subprocess.run([str(CPOP), "match", "--blue", blue, "--yellow", yellow,
                        "--seed", str(seed), "--duration", str(duration_s),
                        mode, "--record", "none", "--result", str(result), *extra],
                       check=True, stdout=subprocess.DEVNULL, timeout=3600,
                       env={**os.environ, "DISPLAY": ""})
        return json.loads(result.read_text())


def field_frames(teams: dict, side: str) -> tuple[int, int]:
    """A Prolog team's field players' (executed-plan, all) robot-frames."""
    fp = teams.get(side, {}).get("field_players")
    if not fp:
        return (0, 0)
    return (fp["executed_plans"], fp["robot_frames"])


def share(frames: list[int]) -> str:
    return f"{100.0 * frames[0] / frames[1]:.0f}%" if frames[1] else "-"


def median(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def row(name: str, t: Tally) -> str:
    n = t.wins + t.draws + t.losses
    won = f"{100.0 * t.wins / n:.0f}%" if n else "-"
    return (f"{name:<40} {t.wins:>4} {t.draws:>5} {t.losses:>6} "
            f"{t.goals_for:>4}:{t.goals_against:<4} {t.goals_for - t.goals_against:>+5} "
            f"{won:>6}  {share(t.first_frames):>7} {share(t.second_frames):>7}")


def series_tallies(first: str, second: str, seeds: range, duration_s: float,
                   jobs: int, timings: Timings) -> dict[str, Tally]:
    """The series played in both colours, on the tournament's pool
    (tools/tournament.py): a Tally per colour of `first`."""
    specs = [tournament.MatchSpec(seed, colour, first, second, duration_s, ())
             for seed in seeds for colour in ("blue", "yellow")]
    tallies = {"blue": Tally(), "yellow": Tally()}
    for record in tournament.local_results(specs, max(1, jobs)):
        if isinstance(record, Exception):
            raise record
        colour = record["a_side"]
        other = "yellow" if colour == "blue" else "blue"
        t = tallies[colour]
        t.add(record)
        teams = record["prolog_teams"]
        for frames, side in ((t.first_frames, colour), (t.second_frames, other)):
            e, a = field_frames(teams, side)
            frames[0] += e
            frames[1] += a
        timings.speedups.append(record["sim_time_s"] / record["wall_time_s"])
        team = teams.get(colour, {})
        if "latency_ms_p50" in team:
            timings.latency_p50_ms.append(team["latency_ms_p50"])
            timings.latency_p99_ms.append(team["latency_ms_p99"])
        total = team.get("planners_total")
        if total and total["cycles"] > 0:
            timings.cycle_p50_ms.append(total["cycle_ms_p50"])
            timings.cycle_p99_ms.append(total["cycle_ms_p99"])
    return tallies


def main() -> int:
    matches = int(os.environ.get("CPOP_BENCH_MATCHES", "20"))
    first_seed = int(os.environ.get("CPOP_BENCH_FIRST_SEED", "1"))
    durations = [float(d) for d in os.environ.get("CPOP_BENCH_DURATIONS", "60,120").split(",")]
    series = [tuple(s.split("-", 1)) for s in
              os.environ.get("CPOP_BENCH_SERIES", DEFAULT_SERIES).split(",")]
    jobs = int(os.environ.get("CPOP_BENCH_JOBS", "1"))
    latency = os.environ.get("CPOP_BENCH_LATENCY", "1") != "0"
    seeds = range(first_seed, first_seed + matches)
    print(f"{matches} seeds ({seeds.start}..{seeds.stop - 1}) x both colours per series, "
          f"lockstep, synchronous teams, {jobs} at a time")
    first_timings = Timings()
    for duration_s in durations:
        print(f"\nmatches of {duration_s:.0f} s")
        print(f"{'first (colour) vs second':<40} {'wins':>4} {'draws':>5} {'losses':>6} "
              f"{'goals':>9} {'diff':>5} {'won':>6}  {'plans 1':>7} {'plans 2':>7}")
        for i, (first, second) in enumerate(series):
            timings = first_timings if i == 0 else Timings()
            tallies = series_tallies(first, second, seeds, duration_s, jobs, timings)
            for colour in ("blue", "yellow"):
                print(row(f"{first} ({colour}) vs {second}", tallies[colour]))
            print(row(f"{first} (both) vs {second}", tallies["blue"].merge(tallies["yellow"])))
            print(f"{'':<40} sim/wall {median(timings.speedups):.1f}x")
    print(f"\nplans 1, plans 2: the share of each team's field players' robot-frames "
          f"driven by executed plans")
    print(f"{series[0][0]} planner cycle: p50 {median(first_timings.cycle_p50_ms):.3f} ms, "
          f"p99 {median(first_timings.cycle_p99_ms):.3f} ms (median over the first series)")
    print(f"frame-to-command latency, synchronous: p50 {median(first_timings.latency_p50_ms):.3f} ms, "
          f"p99 {median(first_timings.latency_p99_ms):.3f} ms")
    if latency:
        # The same real-time match with the controllers time-shared (the
        # default) and SCHED_FIFO (--controller-realtime, which needs the
        # privilege; the result says which was in effect).
        for label, extra in (("time-shared", ()),
                             ("controller SCHED_FIFO 10", ("--controller-realtime", "10"))):
            live = play("deliberative", "reactive", 1, 30.0, sync=False, extra=extra)
            team = live["prolog_teams"]["blue"]
            print(f"frame-to-command latency, asynchronous (real time, {live['sim_time_s']:.0f} s, "
                  f"{label}, in effect: FIFO {team.get('controller_realtime', 0)}): "
                  f"p50 {team['latency_ms_p50']:.3f} ms, p99 {team['latency_ms_p99']:.3f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
