"""The fast way of reading a command agrees with the strict one.

`quick_command` takes the lockstep loop's common command; everything else
must fall through to `decode` and `parse_command`, which name the fault.
"""

from __future__ import annotations

import json
import random

import pytest

from soccersim.field import MIDDLE
from soccersim.match import Match
from soccersim.protocol import MAX_MESSAGE_BYTES, decode, parse_command, quick_command
from soccersim.teams import chase, command_message

N = MIDDLE.robots_per_team


def strict(raw: bytes, side: str = "blue"):
    return parse_command(decode(raw), side, N)


def test_chase_commands_read_the_same_both_ways():
    match = Match(MIDDLE, match_s=60.0, seed=3)
    for _ in range(200):
        frame = match.frame()
        for side in ("blue", "yellow"):
            wheels = chase(frame, side, MIDDLE)
            raw = json.dumps(command_message(match.seq, wheels)).encode()
            command = quick_command(raw, side, N)
            assert command is not None
            assert command == strict(raw, side)
            match.set_wheels(side, command.wheels)
        match.step()


def test_awkward_floats_read_bit_for_bit_the_same():
    rng = random.Random(7)
    values = [-0.0, 0.0, 5e-324, 2.2250738585072014e-308, 1e308, -1.7976931348623157e308,
              0.1, 1.2, -1.2000000000000002]
    values += [rng.uniform(-2.0, 2.0) for _ in range(200)]
    values += [rng.uniform(-1.0, 1.0) * 10.0 ** rng.randint(-300, 300) for _ in range(200)]
    for k in range(0, len(values) - 1, 2):
        raw = json.dumps({"type": "command", "seq": k, "wheels": [
            {"id": k % N, "left": values[k], "right": values[k + 1]}]}).encode()
        command = quick_command(raw, "blue", N)
        assert command is not None
        assert command == strict(raw)
        assert [repr(v) for v in command.wheels[0][1:]] == [repr(values[k]),
                                                             repr(values[k + 1])]


IRREGULAR = [
    b"{not json",
    b"\xff\xfe",
    b"[1, 2]",
    b'{"type": "field"}',
    b'{"type": "command", "seq": 1.0, "wheels": []}',
    b'{"type": "command", "seq": true, "wheels": []}',
    b'{"type": "command", "seq": -1, "wheels": []}',
    b'{"type": "command", "seq": 99999999999999999999999, "wheels": []}',
    b'{"type": "command", "seq": 1, "wheels": {"id": 0}}',
    b'{"type": "command", "seq": 1, "wheels": [[0, 1.0, 1.0]]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 0, "left": 1, "right": 1.0}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 0, "left": 1.0, "right": NaN}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 0, "left": 1e999, "right": 0.0}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 0, "left": 0.5}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 0.0, "left": 0.5, "right": 0.5}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 5, "left": 0.5, "right": 0.5}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 99999999999999999999, "left": 0.5, '
    b'"right": 0.5}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"team": "yellow", "id": 0, "left": 0.5, '
    b'"right": 0.5}]}',
    b'{"type": "command", "seq": 1, "wheels": [{"id": 1, "left": 0.5, "right": 0.5}, '
    b'{"id": 1, "left": 0.5, "right": 0.5}]}',
    b'{"type": "command", "seq": 1, "wheels": [], "pad": "' + b"x" * MAX_MESSAGE_BYTES + b'"}',
]


@pytest.mark.parametrize("raw", IRREGULAR, ids=range(len(IRREGULAR)))
def test_anything_irregular_goes_the_strict_way(raw):
    assert quick_command(raw, "blue", N) is None


def test_own_team_named_and_an_empty_command_are_common():
    raw = (b'{"type": "command", "seq": 4, "wheels": [{"team": "yellow", "id": 2, '
           b'"left": -0.25, "right": 1.5}]}')
    assert quick_command(raw, "yellow", N) == strict(raw, "yellow")
    empty = b'{"type":"command","seq":0,"wheels":[]}'
    assert quick_command(empty, "blue", N) == strict(empty)
