"""`bin/cpop agent` on PDDL, driven by an environment process in Python.

The environment here is the world: it holds the true state (ground by
unified-planning from the same PDDL files, not by cpop), sends it to the
agent one line per cycle, applies the action the agent answers, and on
purpose injects exogenous changes and action failures.  It checks what
docs/agent-protocol.md promises: one reply line per input line; every
action returned is applicable in the state it was given; a subgoal an
exogenous change achieves is not redone; after a failure the agent still
reaches the goal; goals can be added at run time; bad lines get `noop`
and a reason on stderr; end of input ends the agent with status 0.
"""

from __future__ import annotations

import select
import subprocess
import sys
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent / "pddl"))
import uptools  # noqa: E402  (a helper beside the PDDL files)

TESTS = Path(__file__).resolve().parent
REPO = TESTS.parent
PDDL = TESTS / "pddl"
BLOCKS = REPO / "domains" / "blocks.pddl"
RN = REPO / "domains" / "blocks-rn.pddl"

REPLY_TIMEOUT_S = 60
MAX_CYCLES = 60
# The search of a cycle bounded by plans expanded instead of time.
NODE_BUDGET = ("--cycle-time", "none", "--max-nodes", "2000")


class Agent:
    """A running `bin/cpop agent DOMAIN PROBLEM`, one line in, one line out."""

    def __init__(self, domain: Path, problem: Path, stderr_path: Path, *args: str) -> None:
        self.stderr_path = stderr_path
        self._stderr = open(stderr_path, "w")
        self.proc = subprocess.Popen(
            [str(uptools.CPOP), "agent", str(domain), str(problem), *args],
            stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=self._stderr, text=True)

    def send(self, line: str) -> str:
        """Write one line; return the agent's one reply line."""
        assert self.proc.stdin and self.proc.stdout
        self.proc.stdin.write(line + "\n")
        self.proc.stdin.flush()
        ready, _, _ = select.select([self.proc.stdout], [], [], REPLY_TIMEOUT_S)
        assert ready, f"no reply within {REPLY_TIMEOUT_S} s to {line!r}"
        reply = self.proc.stdout.readline()
        assert reply.endswith("\n"), f"agent ended instead of answering {line!r}: {self.stderr()}"
        return reply.strip()

    def send_bytes(self, line: bytes) -> str:
        """Write one line of raw bytes; return the agent's one reply line."""
        assert self.proc.stdin and self.proc.stdout
        self.proc.stdin.flush()
        self.proc.stdin.buffer.write(line + b"\n")
        self.proc.stdin.buffer.flush()
        ready, _, _ = select.select([self.proc.stdout], [], [], REPLY_TIMEOUT_S)
        assert ready, f"no reply within {REPLY_TIMEOUT_S} s to {line!r}"
        reply = self.proc.stdout.readline()
        assert reply.endswith("\n"), f"agent ended instead of answering {line!r}: {self.stderr()}"
        return reply.strip()

    def perceive(self, state: frozenset[str]) -> str:
        return self.send(" ".join(sorted(state)))

    def close(self) -> int:
        """End of input: the agent exits; its exit status."""
        assert self.proc.stdin
        self.proc.stdin.close()
        return self.proc.wait(timeout=30)

    def kill(self) -> None:
        if self.proc.poll() is None:
            self.proc.kill()
            self.proc.wait()
        self._stderr.close()

    def stderr(self) -> str:
        self._stderr.flush()
        return self.stderr_path.read_text()


@pytest.fixture
def agent_factory(tmp_path: Path):
    agents: list[Agent] = []

    def start(domain: Path, problem: Path, *args: str) -> Agent:
        agent = Agent(domain, problem, tmp_path / f"agent{len(agents)}.err", *args)
        agents.append(agent)
        return agent

    yield start
    for agent in agents:
        agent.kill()


def run_to_goal(agent: Agent, world: uptools.GroundTask, state: frozenset[str],
                fail_every: int = 0) -> tuple[frozenset[str], list[str]]:
    """Drive the agent until a noop in a goal state; every action checked.

    With fail_every = k, every k-th action the agent returns fails: the
    world does not change.
    """
    actions: list[str] = []
    for _ in range(MAX_CYCLES):
        reply = agent.perceive(state)
        if reply == "noop":
            if world.satisfied(state):
                return state, actions
            continue
        assert world.applicable(state, reply), f"{reply} is not applicable in {sorted(state)}"
        actions.append(reply)
        if fail_every and len(actions) % fail_every == 0:
            continue
        state = world.apply(state, reply)
    pytest.fail(f"goal not reached in {MAX_CYCLES} cycles; actions {actions}\n{agent.stderr()}")


TASKS = [
    (BLOCKS, RN),
    (BLOCKS, REPO / "domains" / "blocks-sussman.pddl"),
    (PDDL / "gripper" / "domain.pddl", PDDL / "gripper" / "p01.pddl"),
    (PDDL / "logistics" / "domain.pddl", PDDL / "logistics" / "p02.pddl"),
    (PDDL / "grid" / "domain.pddl", PDDL / "grid" / "p03.pddl"),
]


@pytest.mark.parametrize("domain,problem", TASKS, ids=[f"{d.parent.name}/{p.stem}" for d, p in TASKS])
def test_applicable_actions_reach_the_goal(agent_factory, domain: Path, problem: Path) -> None:
    world = uptools.GroundTask.load(domain, problem)
    agent = agent_factory(domain, problem)
    final, actions = run_to_goal(agent, world, world.init)
    assert world.satisfied(final)
    assert actions
    # Once the goal holds the agent stays idle.
    assert agent.perceive(final) == "noop"
    assert agent.close() == 0


def move_block(state: frozenset[str], block: str, src: str, dst: str) -> frozenset[str]:
    """What another agent (or a slipping gripper) does to the blocks world."""
    removed = {f"(on {block} {src})"}
    if dst != "table":
        removed.add(f"(clear {dst})")
    added = {f"(on {block} {dst})"}
    if src != "table":
        added.add(f"(clear {src})")
    return (state - removed) | added


def test_russell_norvig_scenario(agent_factory) -> None:
    world = uptools.GroundTask.load(BLOCKS, RN)
    # A budget in nodes, not seconds: each reply is the same on any machine.
    agent = agent_factory(BLOCKS, RN, *NODE_BUDGET)
    state = world.init

    # The agent's first move clears d (e is on it).
    first = agent.perceive(state)
    assert first.startswith("(move e d "), first
    assert first != "(move e d b)", "e onto b would block the goal"
    assert world.applicable(state, first)
    state = world.apply(state, first)

    # Before it acts again, another agent puts d on b: the plan's move of d
    # is redundant now and must not be done.
    state = move_block(state, "d", "g", "b")
    second = agent.perceive(state)
    assert second == "(move c f d)"
    assert world.applicable(state, second)

    # The move fails: c lands on a.  The open precondition on(c, d) returns
    # and is planned again from the new state.
    state = move_block(state, "c", "f", "a")
    third = agent.perceive(state)
    assert third == "(move c a d)"
    assert world.applicable(state, third)
    state = world.apply(state, third)
    assert world.satisfied(state)
    assert agent.perceive(state) == "noop"

    # A goal given while the agent runs (the paper's add_new_goals).
    assert agent.send("goal (on a c)") == "noop"
    fourth = agent.perceive(state)
    assert fourth == "(move a table c)"
    state = world.apply(state, fourth)
    assert "(on a c)" in state and world.satisfied(state)
    assert agent.perceive(state) == "noop"
    assert agent.close() == 0


def test_exogenous_subgoal_is_not_redone(agent_factory) -> None:
    domain, problem = PDDL / "gripper" / "domain.pddl", PDDL / "gripper" / "p01.pddl"
    world = uptools.GroundTask.load(domain, problem)
    agent = agent_factory(domain, problem)
    state = world.init
    first = agent.perceive(state)
    assert world.applicable(state, first)
    state = world.apply(state, first)
    # Someone else carries whichever ball the first action did not touch.
    other = "ball2" if "ball1" in first else "ball1"
    state = (state - {f"(at {other} rooma)"}) | {f"(at {other} roomb)"}
    final, actions = run_to_goal(agent, world, state)
    assert world.satisfied(final)
    assert not [a for a in actions if other in a], f"{other} handled again: {actions}"
    assert agent.close() == 0


@pytest.mark.parametrize("domain,problem", [
    (BLOCKS, REPO / "domains" / "blocks-sussman.pddl"),
    (PDDL / "logistics" / "domain.pddl", PDDL / "logistics" / "p02.pddl"),
], ids=["blocks-sussman", "logistics-p02"])
def test_failed_actions_still_reach_the_goal(agent_factory, domain: Path, problem: Path) -> None:
    world = uptools.GroundTask.load(domain, problem)
    agent = agent_factory(domain, problem)
    final, actions = run_to_goal(agent, world, world.init, fail_every=2)
    assert world.satisfied(final)
    # Every failed action had to be tried again (or replaced).
    assert len(actions) >= 2
    assert agent.close() == 0


def test_bad_lines_get_noop_and_a_reason(agent_factory) -> None:
    agent = agent_factory(BLOCKS, RN, *NODE_BUDGET)
    world = uptools.GroundTask.load(BLOCKS, RN)
    assert agent.send("(on c f") == "noop"
    assert agent.send("(fly c f)") == "noop"
    assert agent.send("(on c zz)") == "noop"
    assert agent.send("goal (on a") == "noop"
    assert agent.send("goal [on(a, b)]") == "noop"
    # It goes on: the next good line is planned for.
    reply = agent.perceive(world.init)
    assert world.applicable(world.init, reply), reply
    assert agent.close() == 0
    err = agent.stderr()
    assert "unbalanced parentheses" in err
    assert "undeclared predicate fly" in err
    assert "undeclared object zz" in err
    lines = [line for line in err.splitlines() if line.strip()]
    assert len(lines) >= 5
    assert "Traceback" not in err and "Unknown procedure" not in err


def test_control_bytes_get_one_reply_each(agent_factory) -> None:
    # Each line gets exactly one reply whatever its bytes: a NUL does not
    # end a line, bytes that are not UTF-8 do not end the agent.
    agent = agent_factory(BLOCKS, RN, *NODE_BUDGET)
    world = uptools.GroundTask.load(BLOCKS, RN)
    init = " ".join(sorted(world.init)).encode()
    assert agent.send_bytes(init[:9] + b"\x00" + init[9:]) == "noop"
    assert agent.send_bytes(b"\x1b[A") == "noop"
    assert agent.send_bytes(b"(clear a) \xff\xfe") == "noop"
    assert agent.send_bytes(b"\x00") == "noop"
    # Still one reply a line, in step: the next good line is planned for.
    reply = agent.perceive(world.init)
    assert world.applicable(world.init, reply), reply
    assert agent.close() == 0
    err = agent.stderr()
    assert "stdin:1: the line holds the control character U+0000" in err
    assert "stdin:2: the line holds the control character U+001B" in err
    assert "stdin:3: the line is not UTF-8 text" in err
    assert "stdin:4: the line holds the control character U+0000" in err


def test_end_of_input_exits_0(agent_factory) -> None:
    agent = agent_factory(BLOCKS, RN)
    assert agent.close() == 0


@pytest.mark.parametrize("args,message", [
    ([str(BLOCKS), str(PDDL / "bad" / "wrong-domain.pddl")],
     f"{PDDL / 'bad' / 'wrong-domain.pddl'}:3:12: problem is for domain logistics"),
    ([str(BLOCKS), str(RN), "--depth", "-1"], "--depth must be a non-negative integer: -1"),
])
def test_bad_start_exits_2(args: list[str], message: str) -> None:
    # Nothing is read: the agent ends before the first line.
    proc = subprocess.run([str(uptools.CPOP), "agent", *args], input="(clear a)\n",
                          capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stdout == ""
    assert message in proc.stderr
