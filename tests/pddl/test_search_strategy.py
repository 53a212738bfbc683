"""`bin/cpop plan` search strategies: --weight, --heuristic, --flaw-order.

Every plan a strategy finds is checked by unified-planning's validator
(tests/pddl/uptools.py).  The PDDL default (no strategy option) is the
portfolio pl/cli.pl documents, ZLIFO with ADDR taking turns with LCFR
with h_add; the plans show which of the two found them.  Bad values exit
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


def test_pddl_default_is_the_portfolio() -> None:
    # gripper p02: LCFR with h_add alone finds a 9-step plan, ZLIFO with
    # ADDR the 8-step one, and finds it first, so the portfolio returns it.
    domain, problem = task_files("gripper", "p02")
    default = uptools.cpop_plan(domain, problem)
    zlifo = uptools.cpop_plan(domain, problem, "--heuristic", "addr", "--flaw-order", "zlifo")
    lcfr = uptools.cpop_plan(domain, problem, "--heuristic", "add", "--flaw-order", "lcfr")
    assert default.status == zlifo.status == lcfr.status == 0
    assert default.steps == zlifo.steps
    assert len(default.steps) == 8
    assert len(lcfr.steps) == 9
    for run in (default, lcfr):
        assert uptools.validate(domain, problem, "\n".join(run.steps))[0]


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
