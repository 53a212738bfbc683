"""`bin/cpop tournament`: many matches between two teams, in parallel, with
a win rate you can trust.

Team A (`--blue`) plays team B (`--yellow`) once per seed, and with
`--both-colours` a second time with the colours swapped, so that a side's
advantage cancels. Each match is one `bin/cpop match` (the simulator and the
teams in their own processes, lockstep with synchronous teams: a seed gives
the same match wherever it is played, unless a team misses the simulator's
frame time-out on a machine far too loaded), run by a pool of `--jobs` local
workers or as Ray tasks on a
cluster (`--ray`), the checkout shipped to the workers by Ray's runtime
environment. Every finished match is one JSON line in `--out`, so a rerun
with the same file plays only the seeds still missing. At the end a table
gives, for A as blue, as yellow and in total, W-D-L, goals and the win rate
with its Wilson 95 % score interval; `--plot` draws the running win rate and
the goal-difference histogram.

This is a tool of the checkout, not of the simulator package: it drives the
Prolog teams through bin/cpop, and its Ray and matplotlib dependencies are no
business of a simulator user.
"""

from __future__ import annotations

import argparse
import contextlib
import fcntl
import json
import math
import os
import signal
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor, as_completed
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Iterable, Iterator

TOP = Path(__file__).resolve().parents[1]

SIDES = ("blue", "yellow")
# The normal quantile of a two-sided 95 % interval.
Z_95 = 1.959963984540054
# What a Ray worker does not need of the checkout: the venv and the built
# libraries are the worker's own (prepare_checkout), the rest is output.
RAY_EXCLUDES = [".venv", "build", "out", ".git", "__pycache__", ".pytest_cache",
                "*.tgz", "*.egg-info"]
# The longest a match may take beyond its sim time before it is given up on
# (start-up, a slow machine): a match runs at several times real time.
MATCH_SLACK_S = 300.0
# The matches being played on this machine, stopped when the run is.
RUNNING: set[subprocess.Popen] = set()


@dataclass(frozen=True)
class MatchSpec:
    """One match of the tournament: A and B, which colour A plays, the seed."""

    seed: int
    a_side: str
    a: str
    b: str
    duration_s: float
    options: tuple[str, ...]

    @property
    def blue(self) -> str:
        return self.a if self.a_side == "blue" else self.b

    @property
    def yellow(self) -> str:
        return self.b if self.a_side == "blue" else self.a

    @property
    def key(self) -> tuple[int, str]:
        return (self.seed, self.a_side)


# ---------------------------------------------------------------- playing

def match_argv(top: Path, spec: MatchSpec, result_file: Path) -> list[str]:
    """The `bin/cpop match` command line of a match, writing result_file."""
    return [str(top / "bin" / "cpop"), "match", "--blue", spec.blue, "--yellow", spec.yellow,
            "--seed", str(spec.seed), "--duration", f"{spec.duration_s:g}", "--sync",
            "--record", "none", "--result", str(result_file), "--quiet", *spec.options]


def play_match(top: Path, spec: MatchSpec) -> dict[str, Any]:
    """Play one match with the checkout at top; its JSON record.

    Raises RuntimeError naming the match and quoting bin/cpop's error output
    when the match does not finish."""
    with tempfile.TemporaryDirectory(prefix="cpop-tournament-") as scratch:
        result_file = Path(scratch) / "result.json"
        argv = match_argv(top, spec, result_file)
        env = dict(os.environ, SDL_VIDEODRIVER="dummy")
        env.pop("DISPLAY", None)                # headless: never a window per match
        # Its own process group: a match that overruns is stopped whole (the
        # simulator and the team processes with it).
        match = subprocess.Popen(argv, cwd=scratch, env=env, stdout=subprocess.PIPE,
                                 stderr=subprocess.PIPE, text=True, start_new_session=True)
        RUNNING.add(match)
        try:
            stdout, stderr = match.communicate(timeout=spec.duration_s + MATCH_SLACK_S)
        except subprocess.TimeoutExpired:
            stop_group(match)
            raise RuntimeError(f"seed {spec.seed} ({spec.blue} v {spec.yellow}): no result "
                               f"after {spec.duration_s + MATCH_SLACK_S:.0f} s") from None
        finally:
            RUNNING.discard(match)
        if match.returncode != 0 or not result_file.exists():
            tail = (stderr or stdout).strip().splitlines()[-5:]
            raise RuntimeError(f"seed {spec.seed} ({spec.blue} v {spec.yellow}): bin/cpop "
                               f"match exited {match.returncode}: " + " | ".join(tail))
        result = json.loads(result_file.read_text())
    return match_record(spec, result)


def stop_group(process: subprocess.Popen) -> None:
    """Stop a match's process group: TERM, and KILL what is left after a while."""
    for sig, wait_s in ((signal.SIGTERM, 10.0), (signal.SIGKILL, None)):
        try:
            os.killpg(process.pid, sig)
        except ProcessLookupError:
            return
        try:
            process.wait(timeout=wait_s)
            return
        except subprocess.TimeoutExpired:
            continue


def match_record(spec: MatchSpec, result: dict[str, Any]) -> dict[str, Any]:
    """The JSON line of a played match: its spec, the score, A's outcome, the
    goals (sim time, side), the frames played and the frames a team missed."""
    score = result["score"]
    a_goals = score[spec.a_side]
    b_goals = score["yellow" if spec.a_side == "blue" else "blue"]
    return {**asdict(spec), "options": list(spec.options), "blue": spec.blue,
            "yellow": spec.yellow, "score": score, "a_goals": a_goals, "b_goals": b_goals,
            "outcome": outcome(a_goals, b_goals),
            "goals": [[event["t"], event["team"]] for event in result["events"]
                      if event["type"] == "goal"],
            "frames": result["frames"], "wall_time_s": result["wall_time_s"],
            "sim_time_s": result.get("sim_time_s"),
            "prolog_teams": {side: team_summary(team)
                             for side, team in result.get("prolog_teams", {}).items()},
            # Frames a team missed the simulator's time-out on: a match with
            # any is not the seed's lockstep match.
            "frame_timeouts": sum(team.get("timeouts", 0)
                                  for team in result.get("teams", {}).values())}


def team_summary(team: dict[str, Any]) -> dict[str, Any]:
    """What a match line keeps of a Prolog team's statistics: how its field
    players' robot-frames were driven, its frame-to-command latency and its
    planners' cycle times (bench/bench_match.py reads them)."""
    keep = ("field_players", "latency_ms_p50", "latency_ms_p99")
    summary = {key: team[key] for key in keep if key in team}
    total = team.get("planners", {}).get("total")
    if total:
        summary["planners_total"] = total
    return summary


def outcome(a_goals: int, b_goals: int) -> str:
    """W, D or L for A."""
    return "W" if a_goals > b_goals else "L" if a_goals < b_goals else "D"


def prepare_checkout(top: Path) -> None:
    """Make a checkout shipped to a Ray worker runnable: `.venv/bin/python`
    runs the worker's own interpreter (which has requirements.txt installed),
    and the foreign libraries are built for the worker's machine. Tasks on
    one node share the unpacked checkout, so this runs under a lock."""
    with open(top / ".prepare.lock", "w") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX)
        python = top / ".venv" / "bin" / "python"
        if not python.exists():
            # A script, not a symlink: a venv's interpreter finds its
            # packages only when started from its own bin/.
            python.parent.mkdir(parents=True, exist_ok=True)
            python.write_text(f'#!/bin/sh\nexec "{sys.executable}" "$@"\n')
            python.chmod(0o755)
        built = subprocess.run([str(top / "scripts" / "build-foreign.sh"), "build/lib"],
                               cwd=top, capture_output=True, text=True)
        if built.returncode != 0:
            raise RuntimeError(f"building the foreign libraries on the worker failed: "
                               f"{built.stderr.strip()}")


def play_on_worker(spec: MatchSpec) -> dict[str, Any]:
    """A Ray task: the working directory is the shipped checkout."""
    top = Path.cwd()
    prepare_checkout(top)
    return play_match(top, spec)


def local_results(specs: list[MatchSpec], jobs: int) -> Iterator[dict[str, Any] | Exception]:
    """Play specs on `jobs` local workers; records (or errors) as they finish."""
    with ThreadPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(play_match, TOP, spec) for spec in specs]
        try:
            for future in as_completed(futures):
                error = future.exception()
                yield error if error is not None else future.result()
        finally:
            for future in futures:
                future.cancel()
            for match in list(RUNNING):
                stop_group(match)


def ray_results(specs: list[MatchSpec], address: str,
                jobs: int) -> Iterator[dict[str, Any] | Exception]:
    """Play specs as Ray tasks of one CPU each on the cluster at address
    (`local`: a private instance of `jobs` CPUs, started and stopped here)."""
    if address == "local":
        # A private instance talks over loopback only (Ray otherwise binds
        # and dials the machine's outward address even for one node).
        os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
    import ray

    if __name__ != "__main__":
        # Imported (by a test or a bench): send the code, not a module name
        # the workers could not import.
        ray.cloudpickle.register_pickle_by_value(sys.modules[__name__])
    local = ({"num_cpus": jobs, "include_dashboard": False, "_node_ip_address": "127.0.0.1"}
             if address == "local" else {})
    try:
        ray.init(address=address, logging_level="warning", log_to_driver=False,
                 runtime_env={"working_dir": str(TOP), "excludes": RAY_EXCLUDES}, **local)
    except (ConnectionError, ValueError, RuntimeError) as error:
        raise SystemExit(f"cpop tournament: --ray {address}: {error}") from None
    try:
        task = ray.remote(num_cpus=1, max_retries=0)(play_on_worker)
        pending = [task.remote(spec) for spec in specs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            try:
                yield ray.get(done[0])
            except ray.exceptions.RayTaskError as error:
                yield RuntimeError(str(error.cause))
    finally:
        ray.shutdown()


# ---------------------------------------------------------------- counting

def wilson_interval(wins: int, n: int, z: float = Z_95) -> tuple[float, float]:
    """The Wilson score interval of a proportion wins / n; (0, 1) when n = 0."""
    if n == 0:
        return (0.0, 1.0)
    p = wins / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return (max(0.0, centre - half), min(1.0, centre + half))


@dataclass
class Tally:
    """W-D-L and goals of A over some matches."""

    wins: int = 0
    draws: int = 0
    losses: int = 0
    goals_for: int = 0
    goals_against: int = 0

    @property
    def matches(self) -> int:
        return self.wins + self.draws + self.losses

    def add(self, record: dict[str, Any]) -> None:
        kind = record["outcome"]
        self.wins += kind == "W"
        self.draws += kind == "D"
        self.losses += kind == "L"
        self.goals_for += record["a_goals"]
        self.goals_against += record["b_goals"]

    def wdl(self) -> str:
        return f"{self.wins}-{self.draws}-{self.losses}"


def tallies(records: Iterable[dict[str, Any]]) -> dict[str, Tally]:
    """A's tally as blue, as yellow and in total."""
    table = {"blue": Tally(), "yellow": Tally(), "total": Tally()}
    for record in records:
        table[record["a_side"]].add(record)
        table["total"].add(record)
    return table


def summary_table(a: str, b: str, records: list[dict[str, Any]]) -> str:
    """The closing table: one row per colour of A, and the total."""
    lines = [f"{a} (A) v {b} (B): {len(records)} matches",
             f"{'A plays':<10}{'matches':>8}  {'W-D-L':<12}{'goals':<10}{'win rate':>9}"
             f"  95% interval"]
    for row, tally in tallies(records).items():
        if tally.matches == 0:
            continue
        low, high = wilson_interval(tally.wins, tally.matches)
        rate = tally.wins / tally.matches
        lines.append(f"{row:<10}{tally.matches:>8}  {tally.wdl():<12}"
                     f"{f'{tally.goals_for}:{tally.goals_against}':<10}{100 * rate:>8.1f}%"
                     f"  [{100 * low:.1f}, {100 * high:.1f}]")
    return "\n".join(lines)


def plot(records: list[dict[str, Any]], title: str, path: Path) -> None:
    """Running win rate of A (in seed order) with its Wilson 95 % band, and
    the histogram of A's goal difference, to a PNG."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.ticker import MaxNLocator

    ordered = sorted(records, key=lambda r: (r["seed"], r["a_side"]))
    n = range(1, len(ordered) + 1)
    wins = 0
    rate, low, high = [], [], []
    for k, record in zip(n, ordered):
        wins += record["outcome"] == "W"
        lo, hi = wilson_interval(wins, k)
        rate.append(wins / k)
        low.append(lo)
        high.append(hi)
    diffs = [r["a_goals"] - r["b_goals"] for r in ordered]
    figure, (left, right) = plt.subplots(1, 2, figsize=(11, 4), constrained_layout=True)
    left.fill_between(list(n), low, high, alpha=0.25, label="Wilson 95 % interval")
    left.plot(list(n), rate, label="win rate of A")
    left.set_ylim(0, 1)
    left.set_xlabel("matches (seed order)")
    left.set_ylabel("win rate")
    left.legend(loc="lower right")
    left.grid(alpha=0.3)
    edges = [d - 0.5 for d in range(min(diffs), max(diffs) + 2)]
    right.hist(diffs, bins=edges, edgecolor="black")
    right.set_xlabel("goal difference (A - B)")
    right.set_ylabel("matches")
    right.grid(alpha=0.3)
    for axes in (left, right):
        axes.xaxis.set_major_locator(MaxNLocator(integer=True))
    figure.suptitle(title)
    figure.savefig(path, dpi=100)
    plt.close(figure)


# ---------------------------------------------------------------- the run

def parse_seeds(text: str) -> list[int]:
    """'1-400', '3', '1-5,9,20-22' -> the seeds in order, each once."""
    seeds: list[int] = []
    for part in text.split(","):
        first, dash, last = part.strip().partition("-")
        try:
            low = int(first)
            high = int(last) if dash else low
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"--seeds {text!r}: {part!r} is not N or N-M") from None
        if low < 0 or high < low:
            raise argparse.ArgumentTypeError(f"--seeds {text!r}: {part!r} is an empty range")
        seeds.extend(s for s in range(low, high + 1) if s not in seeds)
    return seeds


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bin/cpop tournament",
        description="Play team A (--blue) against team B (--yellow) once per seed (twice "
                    "with --both-colours), in parallel, one JSON line per match in --out "
                    "(a rerun plays only the missing ones), and print W-D-L, goals and the "
                    "win rate with its Wilson 95% interval, per colour. Options not listed "
                    "here (--rules, --league, --max-nodes, ...) are passed to every "
                    "bin/cpop match.")
    parser.add_argument("--blue", default="deliberative", metavar="A",
                        help="team A, blue in the first match of a seed (default deliberative)")
    parser.add_argument("--yellow", default="reactive", metavar="B",
                        help="team B (default reactive)")
    parser.add_argument("--seeds", type=parse_seeds, default=parse_seeds("1-20"),
                        metavar="LIST", help="seeds, e.g. 1-400 or 1-10,15 (default 1-20)")
    parser.add_argument("--both-colours", action="store_true",
                        help="play every seed twice, A blue then A yellow")
    parser.add_argument("--duration", type=float, default=60.0, metavar="S",
                        help="sim seconds per match, two halves (default 60)")
    parser.add_argument("--jobs", type=int, default=os.cpu_count() or 1, metavar="N",
                        help="matches played at once on this machine (default: its cores, "
                             f"{os.cpu_count()})")
    parser.add_argument("--ray", metavar="ADDRESS",
                        help="play the matches as Ray tasks, one CPU each, on the cluster "
                             "at ADDRESS: host:port, auto (the one `ray start --head` "
                             "started on this machine) or local (a private instance of "
                             "--jobs CPUs for this run); the checkout is shipped to the "
                             "workers, which need swipl, libzmq and requirements.txt")
    parser.add_argument("--out", type=Path, metavar="FILE.jsonl",
                        help="the match lines (default out/tournament-A-B-DURATIONs.jsonl)")
    parser.add_argument("--plot", type=Path, metavar="FILE.png",
                        help="draw the running win rate and the goal-difference histogram")
    parser.add_argument("--no-progress", action="store_true",
                        help="no progress bar on stderr")
    return parser


def read_done(path: Path, specs: list[MatchSpec]) -> dict[tuple[int, str], dict[str, Any]]:
    """The records already in path, by key; ValueError (naming the line) for
    a line that is not JSON or belongs to another tournament."""
    done: dict[tuple[int, str], dict[str, Any]] = {}
    if not path.exists():
        return done
    sample = specs[0]
    expected = {"a": sample.a, "b": sample.b, "duration_s": sample.duration_s,
                "options": list(sample.options)}
    for number, line in enumerate(path.read_text().splitlines(), 1):
        if not line.strip():
            continue
        try:
            record = json.loads(line)
            found = {name: record[name] for name in expected}
            key = (int(record["seed"]), record["a_side"])
        except (ValueError, KeyError, TypeError) as error:
            raise ValueError(f"{path}:{number}: not a tournament match line ({error})") from None
        if found != expected:
            raise ValueError(f"{path}:{number}: a match of another tournament ({found}, this "
                             f"one is {expected}); give another --out")
        done[key] = record
    return done


class Progress:
    """One status line on stderr: matches done, A's W-D-L so far, time left."""

    BAR_WIDTH = 30

    def __init__(self, total: int, already: int, tally: Tally, enabled: bool) -> None:
        self.total = total
        self.already = already
        self.tally = tally
        self.enabled = enabled
        self.redraw = enabled and sys.stderr.isatty()
        self.started = time.monotonic()

    def update(self, done: int) -> None:
        if not self.enabled:
            return
        elapsed = time.monotonic() - self.started
        played = done - self.already
        left = (self.total - done) * elapsed / played if played else float("nan")
        filled = round(self.BAR_WIDTH * done / self.total) if self.total else self.BAR_WIDTH
        bar = "#" * filled + "." * (self.BAR_WIDTH - filled)
        text = (f"[{bar}] {done}/{self.total} matches  W-D-L {self.tally.wdl()}  "
                f"elapsed {_clock(elapsed)}  left {_clock(left)}")
        if self.redraw:
            print("\r" + text, end="", file=sys.stderr, flush=True)
        else:
            print(text, file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.redraw:
            print(file=sys.stderr)


def _clock(seconds: float) -> str:
    if math.isnan(seconds):
        return "?"
    minutes, secs = divmod(round(seconds), 60)
    hours, minutes = divmod(minutes, 60)
    return f"{hours}:{minutes:02d}:{secs:02d}" if hours else f"{minutes}:{secs:02d}"


def main(argv: list[str] | None = None) -> int:
    """Run a tournament; 0 when every match was played, 1 if some failed, 2
    for bad options or a --out file of another tournament."""
    parser = build_parser()
    args, options = parser.parse_known_args(argv)
    if not args.duration > 0:
        parser.error(f"--duration {args.duration:g}: not a positive number of seconds")
    if args.jobs < 1:
        parser.error(f"--jobs {args.jobs}: not a positive number of matches at once")
    sides = SIDES if args.both_colours else SIDES[:1]
    specs = [MatchSpec(seed, side, args.blue, args.yellow, args.duration, tuple(options))
             for seed in args.seeds for side in sides]
    out = args.out or TOP / "out" / f"tournament-{args.blue}-{args.yellow}-{args.duration:g}s.jsonl"
    try:
        done = read_done(out, specs)
    except ValueError as error:
        print(f"cpop tournament: {error}", file=sys.stderr)
        return 2
    wanted = {spec.key for spec in specs}
    records = [record for key, record in done.items() if key in wanted]
    todo = [spec for spec in specs if spec.key not in done]
    tally = tallies(records)["total"]
    progress = Progress(len(specs), len(records), tally, not args.no_progress)
    failures: list[str] = []
    out.parent.mkdir(parents=True, exist_ok=True)
    if todo:
        results = (ray_results(todo, args.ray, args.jobs) if args.ray
                   else local_results(todo, args.jobs))
        progress.update(len(records))
        with open(out, "a") as lines, contextlib.closing(results):
            for result in results:
                if isinstance(result, Exception):
                    failures.append(str(result))
                else:
                    lines.write(json.dumps(result) + "\n")
                    lines.flush()
                    records.append(result)
                    tally.add(result)
                progress.update(len(records) + len(failures))
        progress.close()
    print(summary_table(args.blue, args.yellow, records))
    print(f"matches: {out}")
    if args.plot and records:
        plot(records, f"{args.blue} (A) v {args.yellow} (B), {args.duration:g} s matches",
             args.plot)
        print(f"plot: {args.plot}")
    for failure in failures:
        print(f"cpop tournament: {failure}", file=sys.stderr)
    if failures:
        print(f"cpop tournament: {len(failures)} matches failed; a rerun plays them",
              file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except KeyboardInterrupt:
        print("\ncpop tournament: stopped; the matches played are kept, a rerun plays the rest",
              file=sys.stderr)
        sys.exit(130)
