"""pop.pl's search strategies on PDDL tasks, through `bin/cpop plan`
(--weight, --heuristic, --flaw-order) and through pop_search/5 itself for
the strategies bin/cpop has no flag for (LCFR-Loc-Conf, least-resolutions
threats, hFF, greedy search, the work tie-break, no-effect pruning,
forward chaining).

Every plan a strategy finds is checked by unified-planning's validator
(tests/pddl/uptools.py).  The PDDL default (no strategy option) is
pop:pddl_search_options/1, a portfolio whose first strategy is forward
chaining; the plans show which strategy found them.  Bad values exit
with status 2 and a message naming the option, never a stack trace.
"""

from __future__ import annotations

import re
import subprocess
from pathlib import Path

import pytest

import uptools

PDDL = Path(__file__).resolve().parent
TASKS = [("gripper", "p02"), ("logistics", "p02"), ("blocks", "p03")]
STRATEGIES = [
    ["--weight", "5"],
    ["--heuristic", "addr"],
    ["--flaw-order", "zlifo"],
    ["--weight", "2", "--heuristic", "addr", "--flaw-order", "zlifo"],
]
STACK_TRACE = re.compile(r"^\s*\[\d+\]|Traceback|goal \(directive\) failed", re.MULTILINE)


def task_files(domain: str, problem: str) -> tuple[Path, Path]:
    return PDDL / domain / "domain.pddl", PDDL / domain / f"{problem}.pddl"


@pytest.mark.parametrize("strategy", STRATEGIES, ids=" ".join)
@pytest.mark.parametrize("task", TASKS, ids="/".join)
def test_strategy_plans_are_valid(task: tuple[str, str], strategy: list[str]) -> None:
    domain, problem = task_files(*task)
    run = uptools.cpop_plan(domain, problem, "--time-limit", "30", *strategy)
    assert run.status == 0, run.stderr
    valid, reason = uptools.validate(domain, problem, "\n".join(run.steps))
    assert valid, f"{reason}\n" + "\n".join(run.steps)


def pop_plan(domain: Path, problem: Path, options: str) -> list[str]:
    """The IPC-format steps pop_search/5 finds with Options (a Prolog list)."""
    goal = (f"pddl_load('{domain}', '{problem}', D, S, G), initial_plan(G, P0), "
            f"pop_search(D, S, P0, plan(P, _), [depth(60), max_nodes(20000)|{options}]), "
            "plan_steps(P, Steps), "
            "forall(member(A, Steps), (pddl_action_text(D, A, T), format('~s~n', [T])))")
    proc = subprocess.run(
        ["swipl", "-g", "use_module(pl/pop)", "-g", "use_module(pl/pddl)", "-g", goal,
         "-t", "halt"],
        cwd=uptools.REPO, capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.split("\n")[:-1]


POP_STRATEGIES = [
    "[flaw_order(lcfr_loc_conf)]",
    "[flaw_order(lcfr_loc_conf), threat_order(lr)]",
    "[threat_order(lr), flaw_order(zlifo)]",
    "[heuristic(ff)]",
    "[heuristic(ff), search(greedy), tie_break(work)]",
    "[heuristic(ff), flaw_order(lcfr_loc_conf), prune_no_effect(true)]",
    "[search(forward)]",
]


@pytest.mark.parametrize("options", POP_STRATEGIES)
@pytest.mark.parametrize("task", TASKS, ids="/".join)
def test_pop_strategy_plans_are_valid(task: tuple[str, str], options: str) -> None:
    domain, problem = task_files(*task)
    steps = pop_plan(domain, problem, options)
    valid, reason = uptools.validate(domain, problem, "\n".join(steps))
    assert valid, f"{reason}\n" + "\n".join(steps)


def test_lcfr_loc_conf_finds_the_shortest_gripper_plan() -> None:
    # gripper p02 (4 balls): LCFR with h_add finds a 9-step plan;
    # LCFR-Loc-Conf works on the free/at-robby conflicts first and finds
    # the shortest, 8 steps (A*: h_add does not overestimate there)
    domain, problem = task_files("gripper", "p02")
    lcfr = pop_plan(domain, problem, "[]")
    loc_conf = pop_plan(domain, problem, "[flaw_order(lcfr_loc_conf)]")
    assert (len(lcfr), len(loc_conf)) == (9, 8)
    assert uptools.validate(domain, problem, "\n".join(loc_conf))[0]


def test_pddl_default_is_the_portfolio() -> None:
    # gripper p02: the portfolio's first strategy, forward chaining,
    # finds its plan in its first turn, so bin/cpop plan without a
    # strategy prints it
    domain, problem = task_files("gripper", "p02")
    default = uptools.cpop_plan(domain, problem)
    assert default.status == 0, default.stderr
    first = pop_plan(domain, problem, "[search(forward)]")
    assert default.steps == first
    assert uptools.validate(domain, problem, "\n".join(default.steps))[0]


def test_forward_solves_what_plan_space_does_not() -> None:
    # blocks task05 of bench/ipc (5 blocks, a tower of three to rebuild
    # into one of five): none of the plan-space strategies finds a plan in
    # 20,000 expansions (bench/results/planner-2.md); forward chaining
    # does, within pop_plan's budget
    domain = uptools.REPO / "bench" / "ipc" / "blocks" / "domain.pddl"
    problem = domain.with_name("task05.pddl")
    steps = pop_plan(domain, problem, "[search(forward)]")
    valid, reason = uptools.validate(domain, problem, "\n".join(steps))
    assert valid, f"{reason}\n" + "\n".join(steps)


def test_prolog_domain_takes_a_strategy() -> None:
    proc = subprocess.run(
        [str(uptools.CPOP), "plan", "--domain", "blocks",
         "--state", "[on(c,a),on(a,table),on(b,table),clear(c),clear(b)]",
         "--goal", "[on(a,b),on(b,c)]", "--weight", "5", "--flaw-order", "zlifo"],
        capture_output=True, text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split() == ["move(c,a,table)", "move(b,table,c)", "move(a,table,b)"]


@pytest.mark.parametrize("args,message", [
    (["--weight", "0.5"], "--weight must be a number of at least 1: 0.5"),
    (["--weight", "heavy"], "--weight must be a non-negative number: heavy"),
    (["--heuristic", "ff"], "--heuristic must be add or addr: ff"),
    (["--flaw-order", "fifo"], "--flaw-order must be lcfr or zlifo: fifo"),
])
def test_bad_strategy_exit_2(args: list[str], message: str) -> None:
    domain, problem = task_files("blocks", "p01")
    run = uptools.cpop_plan(domain, problem, *args)
    assert run.status == 2
    assert message in run.stderr
    assert run.steps == []
    assert not STACK_TRACE.search(run.stderr), run.stderr
