"""The simulator's ZeroMQ server: teams on a ROUTER, observers on a PUB.

It owns one `Match`, the sockets, and what each message means: it checks
every message against the protocol; a bad one gets an `error` reply and a
log line with a count, and the match goes on. Who holds which side is the
team table's (seating.py), when the match steps the scheduler's
(scheduler.py: lockstep or real time), the built-in teams their own
(teams.py). Frames also go to sinks (a log file, a GIF recorder, a
window), which know nothing of sockets.
"""

from __future__ import annotations

import ipaddress
import itertools
import json
import logging
import shutil
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

import zmq

from . import field as fira
from .curve import OBSERVER_DOMAIN, TEAM_DOMAIN, Gatekeeper, load_server_keys, serve_securely
from .match import Match
from .protocol import (MODES, Command, ProtocolError, decode, encode, parse_annotation,
                       parse_command, parse_hello, quick_command)
from .referee import RULES
from .scheduler import SCHEDULERS
from .seating import Team, TeamTable
from .teams import POLICIES, TEAM_CHOICES, BuiltinTeams
from .zmqfast import EVENTS, POLLIN, SNDMORE
from .zmqfast import get as _get, recv as _recv, send as _send

log = logging.getLogger(__name__)

# Each server's inproc:// name for its built-in teams is new: libzmq
# releases a closed socket's name some time after close(), and a server
# made at the address (id()) of an earlier one could find it still bound.
_INPROC_NAMES = itertools.count()

DISCONNECT_BYTES = 16 * 1024 * 1024
OBSERVER_FIELD_EVERY = 60          # frames: once a second of sim time
BUILTIN_TRANSPORTS = ("inproc", "ipc", "tcp")
# RCVMORE as pyzmq's own enum member: its backend turns an int option into
# that enum on every call, which an enum member skips.
_RCVMORE_OPTION = zmq.SocketOption.RCVMORE


@dataclass
class ServerConfig:
    """Everything `serve` can be told; the defaults are the protocol's."""

    host: str = "127.0.0.1"
    port: int = 5555                  # teams; 0 picks a free port
    observer_port: int | None = None  # default: port + 1 (or free, if port is 0)
    mode: str = "lockstep"
    rules: str = "fira"               # fira: with the goal-area rules; basic: without
    league: str = "middle"
    seed: int = 0
    duration_s: float = fira.DEFAULT_MATCH_S
    frame_timeout_s: float = 0.25
    start_timeout_s: float = 10.0
    blue: str = "external"
    yellow: str = "external"
    max_wheel_speed_mps: float | None = None
    builtin_transport: str = "inproc"  # how built-in teams play: inproc, ipc or tcp
    curve_dir: str | None = None      # CURVE keys (curve.py); required off loopback

    def check(self) -> None:
        """Raise ValueError naming the first bad option."""
        if self.mode not in MODES:
            raise ValueError(f"--mode {self.mode!r}: expected one of {', '.join(MODES)}")
        if self.rules not in RULES:
            raise ValueError(f"--rules {self.rules!r}: expected one of {', '.join(RULES)}")
        for side in fira.SIDES:
            choice = getattr(self, side)
            if choice not in TEAM_CHOICES:
                raise ValueError(f"--{side} {choice!r}: expected one of {', '.join(TEAM_CHOICES)}")
        for name in ("duration_s", "frame_timeout_s"):
            if not getattr(self, name) > 0:
                raise ValueError(f"{name} must be positive, not {getattr(self, name)}")
        if self.builtin_transport not in BUILTIN_TRANSPORTS:
            raise ValueError(f"--builtin-transport {self.builtin_transport!r}: expected one "
                             f"of {', '.join(BUILTIN_TRANSPORTS)}")
        if self.start_timeout_s < 0:
            raise ValueError("start_timeout_s must not be negative")
        if not 0 <= self.port < 65536:
            raise ValueError(f"--port {self.port} is not a port")
        if self.curve_dir is None and not is_loopback(self.host):
            raise ValueError(
                f"--host {self.host} is not a loopback address: without authentication "
                f"anyone who can reach it could play a side or take one over. Give "
                f"--curve-dir DIR (make the keys with `soccersim keys DIR`), or bind 127.0.0.1")
        fira.field_for(self.league, self.max_wheel_speed_mps)


def is_loopback(host: str) -> bool:
    """True for localhost and the loopback addresses (127.0.0.0/8, ::1)."""
    if host == "localhost":
        return True
    try:
        return ipaddress.ip_address(host).is_loopback
    except ValueError:
        return False            # a name or a wildcard: not known to be loopback


def _user_id(frame: zmq.Frame) -> str | None:
    """The Z85 public key a CURVE peer authenticated with (None in-process,
    where there is no handshake)."""
    try:
        return frame.get("User-Id")
    except zmq.ZMQError:
        return None


class FrameSink(Protocol):
    """Something that sees every frame: a log, a recorder, a window."""

    def frame(self, match: Match, text: str) -> None: ...

    def close(self) -> None: ...


class Server:
    """One match served over ZeroMQ. `bind`, then `run`; `close` always.

    The server owns the sockets and what a message means; the team table
    (`table`) who holds which side, the scheduler (`scheduler`) when the
    match steps, the built-in teams (`builtin`) their own clients.
    """

    def __init__(self, config: ServerConfig, sinks: list[FrameSink] | None = None,
                 context: zmq.Context | None = None) -> None:
        config.check()
        self.config = config
        self.field = fira.field_for(config.league, config.max_wheel_speed_mps)
        self.match = Match(self.field, match_s=config.duration_s, seed=config.seed,
                           rules=config.rules)
        self.sinks = list(sinks or [])
        self.keys = load_server_keys(config.curve_dir) if config.curve_dir else None
        # With CURVE the ZAP handler belongs to a context: a context of our
        # own, so that no other socket of the process is asked about.
        self._own_context = context is None and self.keys is not None
        self.context = context or (zmq.Context() if self._own_context else zmq.Context.instance())
        self._gatekeeper: Gatekeeper | None = None
        self._user_id: str | None = None    # of the message being handled, with CURVE
        self.router: zmq.Socket | None = None
        self.pub: zmq.Socket | None = None
        self.team_endpoint = ""
        self.observer_endpoint = ""
        self.table = TeamTable(self._side_keys())
        self.scheduler = SCHEDULERS[config.mode](self.match, self.table, self,
                                                 config.frame_timeout_s)
        self.builtin = BuiltinTeams(self.context)
        self.wall_s = 0.0
        self.cpu_s = 0.0            # CPU time of the thread that ran the match
        self._started = False           # frame 0 has gone out
        self._annotations_json: str | None = None
        self._ipc_dir: str | None = None

    def _side_keys(self) -> dict[str, str | None] | None:
        """Which User-Id may play each side with CURVE: the side's key, or
        none at all (in-process) for a built-in team over inproc://."""
        if self.keys is None:
            return None
        in_process = self.config.builtin_transport == "inproc"
        return {side: None if in_process and getattr(self.config, side) in POLICIES
                else key.decode() for side, key in self.keys.sides.items()}

    def stop(self) -> None:
        """Ask a running match (in another thread) to end after this frame."""
        self.scheduler.stop()

    # ------------------------------------------------------------ sockets

    def bind(self) -> tuple[str, str]:
        """Bind both sockets; return (team endpoint, observer endpoint)."""
        host = self.config.host
        self.router = self.context.socket(zmq.ROUTER)
        self.router.setsockopt(zmq.LINGER, 500)
        self.router.setsockopt(zmq.ROUTER_MANDATORY, 0)
        # Up to 16 MiB reaches decode(), which answers too_large; libzmq
        # disconnects a peer that sends more, so no one can exhaust memory.
        self.router.setsockopt(zmq.MAXMSGSIZE, DISCONNECT_BYTES)
        self.pub = self.context.socket(zmq.PUB)
        self.pub.setsockopt(zmq.LINGER, 500)
        if self.keys is not None:
            self._gatekeeper = Gatekeeper(self.context, self.keys)
            serve_securely(self.router, self.keys, TEAM_DOMAIN)
            serve_securely(self.pub, self.keys, OBSERVER_DOMAIN)
        self._poller = zmq.Poller()
        self._poller.register(self.router, zmq.POLLIN)
        self.team_endpoint = self._bind(self.router, host, self.config.port)
        observer_port = self.config.observer_port
        if observer_port is None:
            observer_port = self.config.port + 1 if self.config.port else 0
        self.observer_endpoint = self._bind(self.pub, host, observer_port)
        self.builtin_endpoint = self.team_endpoint
        wants_builtin = bool(self._builtin_policies())
        if wants_builtin and self.config.builtin_transport == "inproc":
            # The built-in teams play in this process, on this thread: each
            # is a DEALER of this context, connected over inproc:// (no
            # I/O thread, no other process to wake), and answers a frame
            # as soon as it is sent. Same protocol, same checks.
            self.builtin_endpoint = f"inproc://soccersim-teams-{next(_INPROC_NAMES)}"
            self.router.bind(self.builtin_endpoint)
        elif wants_builtin and self.config.builtin_transport == "ipc":
            # The built-in teams are our own children on this machine: a
            # Unix socket in a private directory, bound by the same ROUTER,
            # halves the round trip of loopback TCP. Same protocol, same
            # checks; outside teams use the TCP endpoint.
            self._ipc_dir = tempfile.mkdtemp(prefix="soccersim-")
            self.builtin_endpoint = f"ipc://{self._ipc_dir}/teams"
            self.router.bind(self.builtin_endpoint)
        return self.team_endpoint, self.observer_endpoint

    @staticmethod
    def _bind(socket: zmq.Socket, host: str, port: int) -> str:
        socket.bind(f"tcp://{host}:{port}" if port else f"tcp://{host}:*")
        return socket.getsockopt_string(zmq.LAST_ENDPOINT)

    def _builtin_policies(self) -> dict[str, str]:
        return {side: getattr(self.config, side) for side in fira.SIDES
                if getattr(self.config, side) in POLICIES}

    def start_builtin_teams(self) -> None:
        """Start the built-in teams the config names, as ZeroMQ clients: in
        this process over inproc://, or as child processes."""
        self.builtin.start(self._builtin_policies(), self.builtin_endpoint,
                           in_process=self.config.builtin_transport == "inproc",
                           curve_dir=self.config.curve_dir)

    def close(self) -> None:
        """Stop built-in teams, close sinks and sockets. Safe to call twice."""
        self.builtin.close(match_over=self.match.over)
        for sink in self.sinks:
            sink.close()
        self.sinks = []
        for socket in (self.router, self.pub):
            if socket is not None:
                socket.close()
        self.router = self.pub = None
        if self._gatekeeper is not None:
            self._gatekeeper.stop()
            self._gatekeeper = None
        if self._own_context and not self.context.closed:
            self.context.term()
        if self._ipc_dir is not None:
            shutil.rmtree(self._ipc_dir, ignore_errors=True)
            self._ipc_dir = None

    # ------------------------------------------------------------ the link

    def pending(self) -> bool:
        # EVENTS, not a receive that may raise zmq.Again: an exception per
        # empty read costs more than the physics of a frame.
        return bool(_get(self.router, EVENTS) & POLLIN)

    def wait(self, timeout_s: float) -> bool:
        return bool(self._poller.poll(max(1, int(timeout_s * 1000 + 0.999))))

    def play_local(self) -> None:
        """Let the in-process built-in teams read and answer what they have."""
        self.builtin.play_queued(self.match.seq)

    def receive_one(self) -> None:
        """Receive and handle one queued message."""
        router = self.router
        # A ROUTER always hands over the sender's identity and at least one
        # more part; only after the second is there anything to ask.
        if self.keys is None:
            parts = [_recv(router), _recv(router)]
        else:
            identity, body = _recv(router), router.recv(copy=False)
            self._user_id = _user_id(body)
            parts = [identity, body.bytes]
        while _get(router, _RCVMORE_OPTION):
            parts.append(_recv(router))
        self._handle(parts)

    # ------------------------------------------------------------ messages

    def _send(self, identity: bytes, message: dict[str, Any] | bytes) -> None:
        payload = message if isinstance(message, bytes) else encode(message)
        _send(self.router, identity, SNDMORE)
        _send(self.router, payload, 0)

    def _reject(self, identity: bytes, error: ProtocolError) -> None:
        self.table.reject(identity, error)
        self._send(identity, error.to_json())

    def _handle(self, parts: list[bytes]) -> None:
        identity = parts[0]
        if len(parts) != 2:
            self._reject(identity, ProtocolError("bad_schema", f"a message must be one frame, "
                                                               f"not {len(parts) - 1}"))
            return
        try:
            team = self.table.team_of(identity)
            if team is not None:
                command = quick_command(parts[1], team.side, self.field.robots_per_team)
                if command is not None and command.seq <= self.match.seq:
                    self._apply(team, command)
                    return
            message = decode(parts[1])
            kind = message["type"]
            if kind == "hello":
                self._hello(identity, message)
            elif kind == "command":
                self._command(identity, message)
            elif kind == "annotate":
                self._annotate(identity, message)
            elif kind == "field":
                self._send(identity, {"type": "field", **self.field.to_json()})
            else:
                self._bye(identity)
        except ProtocolError as error:
            self._reject(identity, error)
        except Exception as error:
            # A message that trips a bug here must still not stop the match.
            log.exception("internal error on a message from %r", identity)
            self._reject(identity, ProtocolError(
                "bad_schema", f"the simulator could not handle this message ({error!r})"))

    def _hello(self, identity: bytes, message: dict[str, Any]) -> None:
        hello = parse_hello(message)
        team = self.table.hello(identity, hello, self.match.t_s, self._user_id)
        log.info("%s joined as %s at t=%.3f s", hello.name, hello.side, self.match.t_s)
        self._send(identity, {"type": "welcome", "side": hello.side, "mode": self.config.mode,
                              "field": self.field.to_json()})
        if self._started:
            self._send_frame(team, self.match.frame_json(with_field=True).encode())

    def _sender(self, identity: bytes, what: str) -> Team:
        """The team a connection plays; not_registered if none."""
        team = self.table.team_of(identity)
        if team is None:
            raise ProtocolError("not_registered", f"send hello before {what}")
        return team

    def _command(self, identity: bytes, message: dict[str, Any]) -> None:
        team = self._sender(identity, "commands")
        command = parse_command(message, team.side, self.field.robots_per_team)
        if command.seq > self.match.seq:
            raise ProtocolError("bad_schema", f"command.seq {command.seq} answers a frame not "
                                              f"sent yet (newest is {self.match.seq})", command.seq)
        self._apply(team, command)

    def _annotate(self, identity: bytes, message: dict[str, Any]) -> None:
        team = self._sender(identity, "annotations")
        annotation = parse_annotation(message, team.side, self.field.robots_per_team)
        if annotation.seq > self.match.seq:
            raise ProtocolError("bad_annotation", f"annotate.seq {annotation.seq} is ahead of "
                                                  f"the newest frame sent ({self.match.seq})")
        self.table.take_annotation(team, annotation)

    def _observed(self, text: str) -> str:
        """A frame as observers and sinks get it: with the annotations."""
        table = self.table
        if table.annotations_changed:
            annotations = table.annotations_json()
            self._annotations_json = (None if annotations is None else
                                      json.dumps(annotations, separators=(",", ":")))
            table.annotations_changed = False
        if self._annotations_json is None:
            return text
        return text[:-1] + ',"annotations":' + self._annotations_json + "}"

    def _apply(self, team: Team, command: Command) -> None:
        """Take a checked command for a frame already sent."""
        if self.table.take_command(team, command, self.match.seq, self.match.t_s):
            self.match.set_wheels(team.side, command.wheels)

    def _bye(self, identity: bytes) -> None:
        team = self.table.bye(identity)
        self.match.stop_side(team.side)
        log.info("%s (%s) left at t=%.3f s", team.side, team.name, self.match.t_s)

    def _send_frame(self, team: Team, payload: bytes) -> None:
        self._send(team.identity, payload)
        self.table.stats[team.side].frames_sent += 1
        team.wants_field = False

    def broadcast(self) -> None:
        """Send the frame just made to the teams, the observers and the sinks."""
        # The frame is encoded once; every team (and the observers) gets the
        # same bytes, and the geometry is added only for who needs it.
        match = self.match
        text = match.frame_json()
        payload = text.encode()
        with_field = None
        router, stats = self.router, self.table.stats
        for team in self.table.teams.values():
            if team.wants_field:
                with_field = with_field or match.frame_json(with_field=True).encode()
                self._send_frame(team, with_field)
            else:
                _send(router, team.identity, SNDMORE)
                _send(router, payload, 0)
                stats[team.side].frames_sent += 1
        if self.builtin.local:
            self.play_local()
        observed = self._observed(text)
        if match.seq % OBSERVER_FIELD_EVERY == 0:
            # observers cannot ask for the geometry: they get it regularly
            _send(self.pub, (observed[:-1] + ',"field":' + match.field_json + "}").encode(), 0)
        elif observed is text:
            _send(self.pub, payload, 0)
        else:
            _send(self.pub, observed.encode(), 0)
        if self.sinks:
            self._feed_sinks(observed)

    def _feed_sinks(self, text: str) -> None:
        for sink in list(self.sinks):
            try:
                sink.frame(self.match, text)
            except Exception:
                # A full disk or a lost window must not stop the match.
                log.exception("dropping the frame sink %s", type(sink).__name__)
                self.sinks.remove(sink)
                try:
                    sink.close()
                except Exception:
                    log.exception("closing the dropped sink failed too")

    # ------------------------------------------------------------ running

    def run(self) -> dict[str, Any]:
        """Play the match to its end; return the result."""
        expected = {side for side in fira.SIDES if getattr(self.config, side) != "none"}
        self.scheduler.wait_for_teams(expected, self.config.start_timeout_s)
        self._started = True
        start, start_cpu = time.monotonic(), time.thread_time()
        self.scheduler.run()
        self.wall_s = time.monotonic() - start
        self.cpu_s = time.thread_time() - start_cpu
        return self.result()

    def result(self) -> dict[str, Any]:
        """Final score, events with times, and per-team message statistics."""
        ref = self.match.referee
        frames = self.match.seq + 1
        return {
            "score": dict(ref.score),
            "events": list(ref.history),
            "frames": frames,
            "sim_time_s": round(self.match.t_s, 6),
            "wall_time_s": round(self.wall_s, 6),
            "frames_per_s": round(frames / self.wall_s, 1) if self.wall_s > 0 else None,
            "cpu_time_s": round(self.cpu_s, 6),
            "mode": self.config.mode,
            "rules": self.config.rules,
            "league": self.config.league,
            "seed": self.config.seed,
            "teams": self.table.stats_json(),
            "unregistered_errors": dict(self.table.unregistered_errors),
            "nan_recoveries": self.match.world.nan_recoveries,
        }


def write_result(path: str | Path, result: dict[str, Any]) -> None:
    """Write a result as JSON (atomically: a runner may be waiting for it)."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(json.dumps(result, indent=2) + "\n")
    tmp.replace(path)
