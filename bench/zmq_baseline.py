"""The pyzmq side of bench/bench_zmq.pl: round trips from Python.

bench_zmq.pl measures its Prolog client against this one, both talking to
the same echo peer (tests/support/zmq_peer.py router), so that the ratio
of the two says what the Prolog binding costs over pyzmq.  The message is
read from stdin; the round-trip times, in microseconds, are printed as one
JSON list on stdout.

Modes: "text" sends and receives the message as a str (what zmq_send/2
and zmq_recv/3 do); "json" sends a parsed copy with send_json and parses
the answer with recv_json (what zmq_send_json/2 and zmq_recv_json/3 do).
"""

from __future__ import annotations

import argparse
import json
import sys
import time

import zmq


def round_trips_us(endpoint: str, message: str, count: int, mode: str,
                   warmup: int) -> list[float]:
    """Time count round trips of message through the echo peer at endpoint,
    after warmup untimed ones (connection set-up, caches)."""
    context = zmq.Context()
    socket = context.socket(zmq.DEALER)
    socket.linger = 0
    socket.connect(endpoint)
    value = json.loads(message)
    times_us = []
    try:
        for i in range(warmup + count):
            start_ns = time.perf_counter_ns()
            if mode == "text":
                socket.send_string(message)
                socket.recv_string()
            else:
                socket.send_json(value, separators=(",", ":"))
                socket.recv_json()
            if i >= warmup:
                times_us.append((time.perf_counter_ns() - start_ns) / 1000.0)
    finally:
        socket.close()
        context.term()
    return times_us


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("endpoint", help="the echo peer, e.g. tcp://127.0.0.1:40000")
    parser.add_argument("count", type=int, help="round trips to time")
    parser.add_argument("mode", choices=["text", "json"])
    parser.add_argument("--warmup", type=int, default=200, help="untimed round trips first")
    args = parser.parse_args()
    message = sys.stdin.read()
    json.dump(round_trips_us(args.endpoint, message, args.count, args.mode,
                                  args.warmup), sys.stdout)


if __name__ == "__main__":
    main()
