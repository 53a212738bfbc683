"""Matches benchmark: the deliberative team against the reactive one.

Plays, through `bin/cpop match` (the simulator and two Prolog team
processes, lockstep, synchronous teams, no recording), MATCHES matches
with seeds 1..MATCHES of deliberative (blue) vs reactive (yellow) and of
reactive vs reactive as the baseline, and one real-time match with
asynchronous teams for the frame-to-command latency, played twice: the
controller threads time-shared, then SCHED_FIFO (--controller-realtime
10). Prints the match table (wins, draws, losses, goal difference), planner cycle time and
frame-to-command latency p50/p99, and sim seconds played per wall second.

A benchmark, not a test: bench/README.md records its figures. The
environment variables CPOP_BENCH_MATCHES (default 20) and
CPOP_BENCH_DURATION_S (default 60) shorten it; CPOP_BENCH_FIRST_SEED
(default 1) plays another series of seeds (FIRST_SEED.. FIRST_SEED +
MATCHES - 1), to check that a change does not only suit seeds 1..20;
CPOP_BENCH_JOBS (default 1) plays that many matches at once: the
outcome of a lockstep match with synchronous teams depends on its seed
alone, so only the timings change with it (they are then of a loaded
machine).
"""

from __future__ import annotations

import json
import os
import statistics
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass, field
from pathlib import Path

TOP = Path(__file__).resolve().parent.parent
CPOP = TOP / "bin" / "cpop"


@dataclass
class Tally:
    """Wins, draws and losses of blue, and the goals, over a series."""
    wins: int = 0
    draws: int = 0
    losses: int = 0
    goals_for: int = 0
    goals_against: int = 0
    speedups: list[float] = field(default_factory=list)
    cycle_p50_ms: list[float] = field(default_factory=list)
    cycle_p99_ms: list[float] = field(default_factory=list)
    latency_p50_ms: list[float] = field(default_factory=list)
    latency_p99_ms: list[float] = field(default_factory=list)

    def add(self, result: dict) -> None:
        blue, yellow = result["score"]["blue"], result["score"]["yellow"]
        self.goals_for += blue
        self.goals_against += yellow
        if blue > yellow:
            self.wins += 1
        elif blue == yellow:
            self.draws += 1
        else:
            self.losses += 1
        self.speedups.append(result["sim_time_s"] / result["wall_time_s"])
        team = result["prolog_teams"]["blue"]
        self.latency_p50_ms.append(team["latency_ms_p50"])
        self.latency_p99_ms.append(team["latency_ms_p99"])
        total = team.get("planners", {}).get("total")
        if total and total["cycles"] > 0:
            self.cycle_p50_ms.append(total["cycle_ms_p50"])
            self.cycle_p99_ms.append(total["cycle_ms_p99"])


def play(blue: str, yellow: str, seed: int, duration_s: float, sync: bool,
         extra: tuple[str, ...] = ()) -> dict:
    """One match through bin/cpop; its merged result file."""
    with tempfile.TemporaryDirectory() as tmp:
        result = Path(tmp) / "result.json"
        mode = "--sync" if sync else "--async"
        subprocess.run([str(CPOP), "match", "--blue", blue, "--yellow", yellow,
                        "--seed", str(seed), "--duration", str(duration_s),
                        mode, "--record", "none", "--result", str(result), *extra],
                       check=True, stdout=subprocess.DEVNULL, timeout=1200,
                       env={**os.environ, "DISPLAY": ""})
        return json.loads(result.read_text())


def median(xs: list[float]) -> float:
    return statistics.median(xs) if xs else float("nan")


def row(name: str, t: Tally) -> str:
    n = t.wins + t.draws + t.losses
    return (f"{name:<28} {t.wins:>4} {t.draws:>5} {t.losses:>6} "
            f"{t.goals_for:>4}:{t.goals_against:<4} {t.goals_for - t.goals_against:>+5} "
            f"{100.0 * t.wins / n:>6.0f}%  {median(t.speedups):>6.1f}x")


def main() -> int:
    matches = int(os.environ.get("CPOP_BENCH_MATCHES", "20"))
    duration_s = float(os.environ.get("CPOP_BENCH_DURATION_S", "60"))
    first_seed = int(os.environ.get("CPOP_BENCH_FIRST_SEED", "1"))
    jobs = int(os.environ.get("CPOP_BENCH_JOBS", "1"))
    seeds = range(first_seed, first_seed + matches)
    series = {"deliberative vs reactive": ("deliberative", "reactive"),
              "reactive vs reactive": ("reactive", "reactive")}
    tallies = {}
    for name, (blue, yellow) in series.items():
        tally = Tally()
        with ThreadPoolExecutor(max_workers=max(1, jobs)) as pool:
            results = pool.map(lambda seed, b=blue, y=yellow:
                               play(b, y, seed, duration_s, sync=True), seeds)
            for result in results:
                tally.add(result)
        tallies[name] = tally
    print(f"{matches} matches of {duration_s:.0f} s each (seeds {seeds.start}..{seeds.stop - 1}), "
          f"lockstep, synchronous teams, {jobs} at a time")
    print(f"{'blue vs yellow':<28} {'wins':>4} {'draws':>5} {'losses':>6} "
          f"{'goals':>9} {'diff':>5} {'won':>7}  {'sim/wall':>7}")
    for name, tally in tallies.items():
        print(row(name, tally))
    d = tallies["deliberative vs reactive"]
    print(f"deliberative planner cycle: p50 {median(d.cycle_p50_ms):.3f} ms, "
          f"p99 {median(d.cycle_p99_ms):.3f} ms (median over matches)")
    print(f"frame-to-command latency, synchronous: p50 {median(d.latency_p50_ms):.3f} ms, "
          f"p99 {median(d.latency_p99_ms):.3f} ms")
    # The same real-time match with the controllers time-shared (the
    # default) and SCHED_FIFO (--controller-realtime, which needs the
    # privilege; the result says which was in effect).
    for label, extra in (("time-shared", ()),
                         ("controller SCHED_FIFO 10", ("--controller-realtime", "10"))):
        live = play("deliberative", "reactive", 1, min(duration_s, 30.0), sync=False,
                    extra=extra)
        team = live["prolog_teams"]["blue"]
        print(f"frame-to-command latency, asynchronous (real time, {live['sim_time_s']:.0f} s, "
              f"{label}, in effect: FIFO {team.get('controller_realtime', 0)}): "
              f"p50 {team['latency_ms_p50']:.3f} ms, p99 {team['latency_ms_p99']:.3f} ms")
    return 0


if __name__ == "__main__":
    sys.exit(main())
