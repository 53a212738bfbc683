/*  Benchmark: round-trip latency of pl/zmq.pl against pyzmq.

    A frame-sized JSON message (a docs/protocol.md frame of 10 robots and
    the ball, about 1.5 KB) goes to an echo peer and back, 10,000 times from
    Prolog and 10,000 times from Python (bench/zmq_baseline.py), both as
    DEALER clients of the same pyzmq ROUTER (tests/support/zmq_peer.py) on
    127.0.0.1, so the ratio of the two is what the Prolog binding costs
    over pyzmq. The rounds of the two alternate, so a busy moment of a
    shared machine falls on both.

    Two modes: `text` (zmq_send/2 + zmq_recv/3 against send_string +
    recv_string: the binding itself) and `json` (zmq_send_json/2 +
    zmq_recv_json/3 against send_json + recv_json: the binding plus each
    language's JSON writer and reader). Prints median and p99 in
    microseconds and the Prolog/pyzmq ratios. Target (issue 3): the
    Prolog side within 1.2x of pyzmq.

    Run: swipl bench/bench_zmq.pl (make bench runs it).
*/

:- use_module(library(process), [process_create/3, process_kill/1, process_wait/2]).
:- use_module(library(readutil), [read_line_to_string/2]).
:- use_module(library(http/json), [json_read/2]).
:- use_module(library(lists), [nth0/3, append/2, numlist/3]).
:- use_module(library(apply), [maplist/2, maplist/4]).

:- prolog_load_context(directory, Dir),
   asserta(user:file_search_path(cpop_bench, Dir)).
:- use_module(cpop_bench('../pl/zmq')).

:- initialization(main, main).

rounds(5).
round_trips_per_round(2000).
warmup_round_trips(200).

main :-
    frame_message(Frame),
    json_compact_string(Frame, Text),
    string_length(Text, Chars),
    setup_call_cleanup(
        start_echo_peer(Peer, Endpoint),
        with_zmq_context(bench_modes(Endpoint, Frame, Text, Chars)),
        stop_echo_peer(Peer)).

bench_modes(Endpoint, Frame, Text, Chars, Ctx) :-
    rounds(Rounds),
    round_trips_per_round(N),
    Total is Rounds * N,
    format("ZeroMQ round trips: ~d-byte JSON frame, ~d per client and mode, ", [Chars, Total]),
    format("DEALER clients of one pyzmq ROUTER echo on 127.0.0.1~n"),
    format("~w~t~8|~w~t~18|~w~t~30|~w~n", [mode, client, 'median us', 'p99 us']),
    forall(member(Mode, [text, json]),
           bench_mode(Ctx, Endpoint, Frame, Text, Mode)).

bench_mode(Ctx, Endpoint, Frame, Text, Mode) :-
    rounds(Rounds),
    zmq_socket(Ctx, dealer, Dealer),
    zmq_connect(Dealer, Endpoint),
    payload(Mode, Frame, Text, Payload),
    warmup_round_trips(W),
    prolog_round_trips(Dealer, Mode, Payload, W, _),
    numlist(1, Rounds, Rs),
    maplist(bench_round(Dealer, Endpoint, Text, Mode, Payload), Rs,
            PyRounds, PlRounds),
    zmq_close(Dealer),
    append(PyRounds, PyTimes),
    append(PlRounds, PlTimes),
    stats(PyTimes, PyMedian, PyP99),
    stats(PlTimes, PlMedian, PlP99),
    MedianRatio is PlMedian / PyMedian,
    P99Ratio is PlP99 / PyP99,
    format("~w~t~8|~w~t~18|~1f~t~30|~1f~n", [Mode, pyzmq, PyMedian, PyP99]),
    format("~w~t~8|~w~t~18|~1f~t~30|~1f~n", [Mode, prolog, PlMedian, PlP99]),
    format("~w~t~8|~w~t~18|~2fx~t~30|~2fx~n", [Mode, ratio, MedianRatio, P99Ratio]).

payload(text, _, Text, Text).
payload(json, Frame, _, Frame).

%   One round: pyzmq first in odd rounds, Prolog first in even ones.
bench_round(Dealer, Endpoint, Text, Mode, Payload, Round, Py, Pl) :-
    round_trips_per_round(N),
    (   Round mod 2 =:= 1
    ->  pyzmq_round_trips(Endpoint, Text, Mode, N, Py),
        prolog_round_trips(Dealer, Mode, Payload, N, Pl)
    ;   prolog_round_trips(Dealer, Mode, Payload, N, Pl),
        pyzmq_round_trips(Endpoint, Text, Mode, N, Py)
    ).

prolog_round_trips(Dealer, Mode, Payload, N, Times) :-
    length(Times, N),
    maplist(prolog_round_trip(Dealer, Mode, Payload), Times).

prolog_round_trip(Dealer, Mode, Payload, Us) :-
    get_time(T0),
    round_trip(Mode, Dealer, Payload),
    get_time(T1),
    Us is (T1 - T0) * 1.0e6.

round_trip(text, Dealer, Text) :-
    zmq_send(Dealer, Text),
    zmq_recv(Dealer, _, infinite).
round_trip(json, Dealer, Frame) :-
    zmq_send_json(Dealer, Frame),
    zmq_recv_json(Dealer, _, infinite).

pyzmq_round_trips(Endpoint, Text, Mode, N, Times) :-
    python(Python),
    absolute_file_name(cpop_bench('zmq_baseline.py'), Script, [access(read)]),
    warmup_round_trips(W),
    process_create(Python, [Script, Endpoint, N, Mode, '--warmup', W],
                   [ stdin(pipe(In)), stdout(pipe(Out)), process(Pid) ]),
    set_stream(In, encoding(utf8)),
    set_stream(Out, encoding(utf8)),
    write(In, Text),
    close(In),
    json_read(Out, Times),
    close(Out),
    process_wait(Pid, Status),
    (   Status == exit(0)
    ->  true
    ;   throw(error(process_error(Script, Status), _))
    ).

stats(Times, Median, P99) :-
    msort(Times, Sorted),
    length(Sorted, N),
    MedianIndex is N // 2,
    P99Index is min(N - 1, ceiling(N * 0.99) - 1),
    nth0(MedianIndex, Sorted, Median),
    nth0(P99Index, Sorted, P99).

python(Python) :-
    absolute_file_name(cpop_bench('../.venv/bin/python'), Python, [access(execute)]).

start_echo_peer(peer(Pid, In, Out), Endpoint) :-
    python(Python),
    absolute_file_name(cpop_bench('../tests/support/zmq_peer.py'), Script, [access(read)]),
    process_create(Python, [Script, router],
                   [ stdin(pipe(In)), stdout(pipe(Out)), process(Pid) ]),
    read_line_to_string(Out, Endpoint),
    must_be(string, Endpoint).

stop_echo_peer(peer(Pid, In, Out)) :-
    catch(process_kill(Pid), error(existence_error(process, _), _), true),
    process_wait(Pid, _),
    close(In, [force(true)]),
    close(Out, [force(true)]).

%   A frame as docs/protocol.md has it, mid-match: 5 robots a side, the
%   ball, full-precision floats as the simulator's physics produces them.
frame_message(_{ type:"frame", seq:1234, t:20.566666666666666, half:1,
                 play_mode:"play", kickoff_team:null,
                 score:_{blue:1, yellow:0},
                 ball:_{x:0.3112345678901234, y: -0.12098765432109876,
                        vx:0.05123456789, vy: -0.0012345678},
                 robots:Robots, events:[] }) :-
    numlist(0, 9, Is),
    maplist(frame_robot, Is, Robots).

frame_robot(I, _{team:Team, id:Id, x:X, y:Y, theta:Theta,
                 vx:Vx, vy:Vy, omega:Omega}) :-
    (   I < 5
    ->  Team = "blue"
    ;   Team = "yellow"
    ),
    Id is I mod 5,
    X is -1.05 + I * 0.2333333333333333,
    Y is sin(I) * 0.8,
    Theta is atan2(sin(I * 1.7), cos(I * 1.7)),
    Vx is cos(I) * 0.61,
    Vy is sin(I * 0.3) * 0.47,
    Omega is (I - 4.5) * 0.731.
