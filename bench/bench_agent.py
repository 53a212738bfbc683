"""The continuous agent in a world that does not hold still: `bin/cpop agent`.

Random blocks worlds (5 and 7 blocks, a random start and a random goal
tower set), driven through the agent's line protocol
(docs/agent-protocol.md) by an environment that is unkind on purpose:

- a clumsy actor: with probability SLIP a move the agent returns puts
  its block somewhere else than it said (another clear block or the
  table);
- other agents: with probability OTHERS, before a perception, someone
  else moves a random clear block to a random legal place.

Each episode is one `bin/cpop agent` process, Prolog domain
(`--domain blocks`) or PDDL (domains/blocks.pddl and a problem file
written for the episode), run until its goal holds or MAX_STEPS
perceptions.  For every configuration it reports:

- goals: the share of episodes whose goal was reached;
- reply p50/p99: the agent's reply time, each episode's first reply
  left out (it pays for loading the domain); and the CPU time the
  agent's thread ran for each reply (Linux's /proc/PID/schedstat), which
  a loaded machine does not inflate as it does the wall time;
- noop run: the longest run of consecutive `noop` replies in states
  where a plan exists, checked by `bin/cpop plan` on the same state and
  goal with `--time-limit` the agent's cycle time and its depth bound;
- bad actions: replies not applicable in the state they answer (must
  be 0).

Targets (issue 14): 100 % of goals on 5 blocks, p99 <= 200 ms, noop run
<= 2.  `--cpop PATH` runs another checkout's bin/cpop (say a baseline
commit) on the same seeds; `--log FILE` writes every episode, one JSON
line each: its seed, start and goal, and for every perception the
goal atoms missing, someone else's move, the reply, its wall and CPU
milliseconds, whether a noop had a plan, and where a slip put the block.

    .venv/bin/python bench/bench_agent.py [--episodes N] [--blocks 5 7]
        [--domains prolog pddl] [--cpop PATH] [--log FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import random
import select
import statistics
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
PDDL_DOMAIN = REPO / "domains" / "blocks.pddl"

MAX_STEPS = 60          # perceptions per episode, as in issue 14's measurement
SLIP = 0.2              # a move lands elsewhere one time in five
OTHERS = 0.1            # someone else moves a block before one perception in ten
CYCLE_TIME_S = 0.1      # bin/cpop agent's default --cycle-time
DEPTH = 12              # bin/cpop agent's default --depth
REPLY_TIMEOUT_S = 120   # a reply slower than this is a hung agent
SEED_BASE = 1400        # episode k of n blocks uses seed SEED_BASE + 100 n + k
NEW_TOWER = 0.4         # a block starts a new tower with this probability

State = frozenset  # of (block, place) pairs: block is on place


def random_state(blocks: list[str], rng: random.Random) -> State:
    """The blocks stacked into random towers on the table."""
    order = blocks[:]
    rng.shuffle(order)
    towers: list[list[str]] = []
    for b in order:
        if not towers or rng.random() < NEW_TOWER:
            towers.append([b])
        else:
            towers[-1].append(b)
    on = set()
    for tower in towers:
        below = "table"
        for b in tower:
            on.add((b, below))
            below = b
    return frozenset(on)


def clear(state: State, blocks: list[str]) -> list[str]:
    covered = {place for _, place in state}
    return [b for b in blocks if b not in covered]


def where(state: State, block: str) -> str:
    return next(place for b, place in state if b == block)


def legal_moves(state: State, blocks: list[str]) -> list[tuple[str, str, str]]:
    free = clear(state, blocks)
    moves = []
    for b in free:
        src = where(state, b)
        for dst in free + ["table"]:
            if dst not in (b, src):
                moves.append((b, src, dst))
    return moves


def apply_move(state: State, move: tuple[str, str, str]) -> State:
    b, src, dst = move
    return frozenset((state - {(b, src)}) | {(b, dst)})


def satisfied(state: State, goal: State) -> bool:
    return goal <= state


def prolog_state(state: State, blocks: list[str]) -> str:
    atoms = [f"on({b},{p})" for b, p in sorted(state)] + [f"clear({b})" for b in clear(state, blocks)]
    return "[" + ",".join(atoms) + "]"


def pddl_state(state: State, blocks: list[str]) -> str:
    atoms = [f"(on {b} {p})" for b, p in sorted(state)]
    atoms += [f"(clear {b})" for b in clear(state, blocks)] + ["(clear table)"]
    return " ".join(atoms)


def pddl_problem(state: State, goal: State, blocks: list[str]) -> str:
    init = pddl_state(state, blocks)
    goals = " ".join(f"(on {b} {p})" for b, p in sorted(goal))
    return (f"(define (problem bench) (:domain blocks)\n"
            f"  (:objects {' '.join(blocks)} - block)\n"
            f"  (:init {init})\n  (:goal (and {goals})))\n")


def parse_reply(reply: str) -> tuple[str, str, str] | None:
    """`move(a,b,table)` or `(move a b table)` as a triple; None for noop."""
    if reply == "noop":
        return None
    text = reply.strip("()").replace("move", "", 1).strip("() ")
    parts = [p.strip() for p in text.replace(",", " ").split()]
    return (parts[0], parts[1], parts[2])


class Agent:
    """A `bin/cpop agent` process; one line in, one reply out."""

    def __init__(self, cpop: Path, args: list[str]) -> None:
        self.proc = subprocess.Popen([str(cpop), "agent", *args], stdin=subprocess.PIPE,
                                     stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)

    def cpu_s(self) -> float:
        """The CPU time the agent's main thread has run, from Linux's schedstat (ns)."""
        with open(f"/proc/{self.proc.pid}/schedstat") as f:
            return int(f.read().split()[0]) / 1e9

    def ask(self, line: str) -> tuple[str, float, float]:
        """The reply to line, its wall time and the agent's CPU time for it (s)."""
        assert self.proc.stdin and self.proc.stdout
        cpu0 = self.cpu_s()
        t0 = time.monotonic()
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        ready, _, _ = select.select([self.proc.stdout], [], [], REPLY_TIMEOUT_S)
        if not ready:
            raise RuntimeError(f"no reply in {REPLY_TIMEOUT_S} s")
        reply = self.proc.stdout.readline().strip()
        return reply, time.monotonic() - t0, self.cpu_s() - cpu0

    def close(self) -> None:
        if self.proc.poll() is None:
            assert self.proc.stdin
            self.proc.stdin.close()
            try:
                self.proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                self.proc.kill()
                self.proc.wait()


def plan_exists(cpop: Path, domain: str, state: State, goal: State, blocks: list[str],
                tmp: Path) -> bool:
    """Whether `bin/cpop plan` finds a plan for state and goal within the cycle time."""
    limits = ["--time-limit", str(CYCLE_TIME_S), "--depth", str(DEPTH)]
    if domain == "prolog":
        goal_text = "[" + ",".join(f"on({b},{p})" for b, p in sorted(goal)) + "]"
        args = ["--domain", "blocks", "--state", prolog_state(state, blocks), "--goal", goal_text]
    else:
        problem = tmp / "check.pddl"
        problem.write_text(pddl_problem(state, goal, blocks))
        args = [str(PDDL_DOMAIN), str(problem)]
    proc = subprocess.run([str(cpop), "plan", *args, *limits], capture_output=True, text=True,
                          timeout=120)
    return proc.returncode == 0


@dataclass
class Episode:
    reached: bool
    steps: int
    replies_s: list[float]
    replies_cpu_s: list[float] = field(default_factory=list)
    noops_with_plan: list[int] = field(default_factory=list)  # lengths of runs
    bad_actions: int = 0
    noops: int = 0
    log: list[dict] = field(default_factory=list)  # one record per perception, for --log
    start: list = field(default_factory=list)
    goal: list = field(default_factory=list)


def episode(cpop: Path, domain: str, n: int, seed: int, tmp: Path) -> Episode:
    rng = random.Random(seed)
    blocks = [chr(ord("a") + i) for i in range(n)]
    state = random_state(blocks, rng)
    goal = random_state(blocks, rng)
    while satisfied(state, goal):
        goal = random_state(blocks, rng)
    if domain == "prolog":
        goal_text = "[" + ",".join(f"on({b},{p})" for b, p in sorted(goal)) + "]"
        agent = Agent(cpop, ["--domain", "blocks", "--goal", goal_text])
        show = prolog_state
    else:
        problem = tmp / f"episode-{seed}.pddl"
        problem.write_text(pddl_problem(state, goal, blocks))
        agent = Agent(cpop, [str(PDDL_DOMAIN), str(problem)])
        show = pddl_state
    result = Episode(False, 0, [], start=sorted(state), goal=sorted(goal))
    run = 0
    try:
        for step in range(MAX_STEPS):
            record: dict = {"step": step + 1}
            if rng.random() < OTHERS:
                other = rng.choice(legal_moves(state, blocks))
                state = apply_move(state, other)
                record["other"] = other
            if satisfied(state, goal):
                result.reached = True
                break
            result.steps = step + 1
            record["missing"] = sorted(goal - state)
            reply, seconds, cpu_s = agent.ask(show(state, blocks))
            result.replies_s.append(seconds)
            result.replies_cpu_s.append(cpu_s)
            record.update(reply=reply, reply_ms=round(1000 * seconds, 1),
                          cpu_ms=round(1000 * cpu_s, 1))
            result.log.append(record)
            move = parse_reply(reply)
            if move is None:
                result.noops += 1
                record["plan_exists"] = plan_exists(cpop, domain, state, goal, blocks, tmp)
                if record["plan_exists"]:
                    run += 1
                else:
                    result.noops_with_plan.append(run)
                    run = 0
                continue
            result.noops_with_plan.append(run)
            run = 0
            if move not in legal_moves(state, blocks):
                result.bad_actions += 1
                record["bad"] = True
                continue
            if rng.random() < SLIP:
                b, src, dst = move
                elsewhere = [m for m in legal_moves(state, blocks) if m[0] == b and m[2] != dst]
                if elsewhere:
                    move = rng.choice(elsewhere)
                    record["slipped_to"] = move
            state = apply_move(state, move)
        else:
            result.reached = satisfied(state, goal)
    finally:
        agent.close()
    result.noops_with_plan.append(run)
    return result


def percentile(xs: list[float], q: float) -> float:
    xs = sorted(xs)
    if not xs:
        return float("nan")
    k = min(len(xs) - 1, max(0, round(q * (len(xs) - 1))))
    return xs[k]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--episodes", type=int, default=10, help="episodes per configuration (default 10)")
    ap.add_argument("--blocks", type=int, nargs="+", default=[5, 7], help="world sizes (default 5 7)")
    ap.add_argument("--domains", nargs="+", default=["prolog", "pddl"], choices=["prolog", "pddl"])
    ap.add_argument("--cpop", type=Path, default=REPO / "bin" / "cpop",
                    help="the bin/cpop to run (default this checkout's)")
    ap.add_argument("--log", type=Path,
                    help="write every episode, perception by perception, to this file "
                         "(JSON lines: seed, start, goal, outcome and the replies)")
    args = ap.parse_args()

    load = os.getloadavg()
    commit = subprocess.run(["git", "-C", str(args.cpop.resolve().parents[1]), "rev-parse", "--short",
                             "HEAD"], capture_output=True, text=True).stdout.strip()
    print(f"bench_agent: {time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, "
          f"{platform.node()} {os.cpu_count()} cores, load {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}, "
          f"bin/cpop at {commit}; {args.episodes} episodes each, <= {MAX_STEPS} perceptions, "
          f"slip {SLIP}, others {OTHERS}")
    print("| domain | blocks | goals reached | steps mean | reply p50 ms | reply p99 ms "
          "| reply CPU p50 / p99 ms | longest noop run with a plan | noops | bad actions |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    status = 0
    log = args.log.open("w") if args.log else None
    with tempfile.TemporaryDirectory() as tmpdir:
        tmp = Path(tmpdir)
        for domain in args.domains:
            for n in args.blocks:
                eps = []
                for k in range(args.episodes):
                    seed = SEED_BASE + 100 * n + k
                    e = episode(args.cpop, domain, n, seed, tmp)
                    eps.append(e)
                    if log:
                        log.write(json.dumps({"domain": domain, "blocks": n, "seed": seed,
                                              "start": e.start, "goal": e.goal,
                                              "reached": e.reached, "steps": e.steps,
                                              "noops": e.noops, "perceptions": e.log}) + "\n")
                        log.flush()
                replies = [s for e in eps for s in e.replies_s[1:]]
                cpu = [s for e in eps for s in e.replies_cpu_s[1:]]
                reached = sum(e.reached for e in eps)
                longest = max(max(e.noops_with_plan) for e in eps)
                bad = sum(e.bad_actions for e in eps)
                print(f"| {domain} | {n} | {reached}/{len(eps)} ({100 * reached / len(eps):.0f} %) "
                      f"| {statistics.mean(e.steps for e in eps):.1f} "
                      f"| {1000 * percentile(replies, 0.5):.0f} | {1000 * percentile(replies, 0.99):.0f} "
                      f"| {1000 * percentile(cpu, 0.5):.0f} / {1000 * percentile(cpu, 0.99):.0f} "
                      f"| {longest} | {sum(e.noops for e in eps)} | {bad} |", flush=True)
                if bad:
                    status = 1
    if log:
        log.close()
    load = os.getloadavg()
    print(f"load at the end {load[0]:.1f} {load[1]:.1f} {load[2]:.1f}")
    return status


if __name__ == "__main__":
    sys.exit(main())
