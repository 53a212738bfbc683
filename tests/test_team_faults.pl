/*  The team's controller against a hand-driven simulator (a real ZeroMQ
    ROUTER on a free port of 127.0.0.1): a frame with a missing field, a
    NaN and a message that is not JSON are skipped and counted, and the
    next good frame is answered.
*/
:- encoding(utf8).
:- use_module('../pl/team').
:- use_module('../pl/zmq').
:- use_module(library(http/json)).

:- begin_tests(team_faults).

frame(Seq, Ball, F) :-
    F = _{type:"frame", seq:Seq, t:0.5, half:1, play_mode:"play",
          kickoff_team:null, score:_{blue:0, yellow:0}, ball:Ball,
          robots:[_{team:"blue", id:1, x: -0.5, y:0.0, theta:0.0,
                    vx:0.0, vy:0.0, omega:0.0}],
          events:[]}.

send(S, Id, Text) :-
    zmq_send_multipart(S, [Id, Text]).

test(bad_frames_are_skipped_and_the_next_answered,
     [ setup(( zmq_context(C), zmq_socket(C, router, S),
               zmq_bind(S, 'tcp://127.0.0.1:*', E) )),
       cleanup(( team_stop(blue), zmq_close(S), zmq_context_close(C) ))
     ]) :-
    team_start(blue, [endpoint(E), strategy(reactive)]),
    zmq_recv_multipart(S, [Id, HelloText], 5000),
    atom_json_dict(HelloText, Hello, []),
    assertion(Hello.type == "hello"),
    assertion(Hello.side == "blue"),
    json_compact_string(_{type:"welcome", side:"blue", mode:"lockstep",
                          field:_{length_m:2.2, width_m:1.8,
                                  robots_per_team:1}}, W),
    send(S, Id, W),
    frame(1, _{x:0.0, y:0.0, vx:0.0}, F1),            % vy missing
    json_compact_string(F1, T1),
    send(S, Id, T1),
    frame(2, _{x:0.0, y:0.0, vx:0.0, vy:0.0}, F2),
    json_compact_string(F2, T2),
    split_string(T2, "", "", [T2s]),
    once(sub_string(T2s, B, _, A, "\"vy\":0.0")),
    sub_string(T2s, 0, B, _, Pre),
    sub_string(T2s, _, A, 0, Post),
    atomic_list_concat([Pre, "\"vy\":NaN", Post], T2nan),
    send(S, Id, T2nan),
    send(S, Id, "{not json"),
    frame(3, _{x:0.2, y:0.1, vx:0.0, vy:0.0}, F3),
    json_compact_string(F3, T3),
    send(S, Id, T3),
    zmq_recv_multipart(S, [Id, CmdText], 5000),
    atom_json_dict(CmdText, Cmd, []),
    assertion(Cmd.type == "command"),
    assertion(Cmd.seq == 3),
    Cmd.wheels = [Wheel],
    assertion(Wheel.id == 1),
    assertion(number(Wheel.left)),
    team_statistics(blue, St),
    assertion(St.frames_skipped =:= 3),
    assertion(St.commands =:= 1).

:- end_tests(team_faults).
