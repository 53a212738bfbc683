:- module(match,
          [ main/0,
            play_match/2                % +Options, -Result
          ]).
:- encoding(utf8).
:- use_module(library(process), [process_create/3, process_kill/2,
                                 process_wait/3]).
:- use_module(library(readutil), [read_line_to_string/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(lists), [member/2, append/3]).
:- use_module(library(apply), [maplist/2, maplist/3]).
:- use_module(library(filesex), [directory_file_path/3, make_directory_path/1]).
:- use_module(library(http/json), [json_read_dict/2, json_write_dict/3]).
:- use_module(library(error), [must_be/2]).
:- use_module(team, [team_run/2]).
:- use_module(command_line,
              [command_table/1, command_options/4, usage_error/2, command_failed/2]).

/** <module> bin/cpop team and bin/cpop match

`bin/cpop team` plays one team against a running simulator (team.pl's
team_run/2 in the main thread) and, with `--stats FILE`, writes the
team's statistics as JSON when the match ends.

`bin/cpop match` plays a whole match: it starts the simulator
(`python -m soccersim serve`, on free ports of 127.0.0.1; built-in `idle`
and `chase` teams run inside it) and a `bin/cpop team` process for each
Prolog side (waiting up to 30 s for them to join: a team's start, its
libraries and threads, takes seconds on a loaded machine), waits for the
match to end, and prints the score, where the
replay and the result are, and each team's statistics. Every process it
started is stopped when it returns, also on an error, an interrupt
(Ctrl-C) or a crashed team.

Defaults (what `make run` plays): deliberative blue against reactive
yellow, 120 s of sim time; with a display ($DISPLAY) a window in real
time, otherwise headless in lockstep (synchronous teams) recording a GIF
under out/.
*/

top_dir(Dir) :-
    module_property(match, file(File)),
    file_directory_name(File, PlDir),
    file_directory_name(PlDir, Dir).

                 /*******************************
                 *             MAIN             *
                 *******************************/

%!  main is det.
%
%   Entry point of `swipl -g match:main pl/match.pl team|match ARGS...`
%   (what bin/cpop runs): status 0 when the command is done, 2 on an
%   error (a message on stderr).

main :-
    current_prolog_flag(argv, Argv),
    (   Argv = [Cmd|Args],
        memberchk(Cmd, [team, match])
    ->  catch(command(Cmd, Args), E,
              ( command_failed(Cmd, E),
                halt(2)
              ))
    ;   format(user_error, "cpop: the command is team or match~n", []),
        halt(2)
    ),
    halt(0).

command(Cmd, Args) :-
    (   command_options(Cmd, Args, Positional, Options)
    ->  (   Positional == []
        ->  run_command(Cmd, Options)
        ;   Positional = [Extra|_],
            usage_error("unexpected argument ~w (try --help)", [Extra])
        )
    ;   true
    ).

run_command(team, Options) :-
    team_command(Options).
run_command(match, Options) :-
    match_command(Options).

%   Ctrl-C or a TERM signal unwinds the match, whose cleanup stops every
%   process it started.
interrupted(Signal) :-
    throw(error(interrupted(Signal), _)).

:- multifile prolog:error_message//1.
prolog:error_message(interrupted(Signal)) -->
    [ 'interrupted (signal ~w): every process stopped'-[Signal] ].

                 /*******************************
                 *           OPTIONS            *
                 *******************************/

%   The flags of `team` and `match`: library(main)'s opt_type/3,
%   opt_help/2 and opt_meta/2 in the modules cpop_team and cpop_match
%   (pl/command_line.pl reads them; --help prints them).

:- command_table(team).
:- command_table(match).

%   bin/cpop team

cpop_team:opt_help(help(header),
                   "Play one team against a running simulator (docs/protocol.md) until the\n\c
                    match ends.\n").
cpop_team:opt_help(help(usage), " --side blue|yellow [options]").

cpop_team:opt_type(side, side, oneof([blue, yellow])).
cpop_team:opt_meta(side, 'blue|yellow').
cpop_team:opt_help(side, "the team's side (required)").

cpop_team:opt_type(strategy, strategy, oneof([deliberative, rakiduam, reactive, simple])).
cpop_team:opt_meta(strategy, 'S').
cpop_team:opt_help(strategy, "deliberative (continuous-POP planners, default), rakiduam \c
                              (Rakiduam 2007's rules), reactive (the same) or simple").

cpop_team:opt_type(fallback, fallback, oneof([rakiduam, simple])).
cpop_team:opt_meta(fallback, 'F').
cpop_team:opt_help(fallback, "what plays a deliberative field player with nothing planned: \c
                              rakiduam (default) or simple").

cpop_team:opt_type(endpoint, endpoint, atom).
cpop_team:opt_meta(endpoint, 'E').
cpop_team:opt_help(endpoint, "the simulator's team endpoint (default tcp://127.0.0.1:5555)").

cpop_team:opt_type(name, name, atom).
cpop_team:opt_meta(name, 'N').
cpop_team:opt_help(name, "the team's name in hello").

cpop_team:opt_type(sync, sync, boolean).
cpop_team:opt_help(sync, "synchronous: each command waits for every planner's answer to \c
                          that frame (for lockstep; budgets in search nodes)").

cpop_team:opt_type(max_nodes, max_nodes, nonneg).
cpop_team:opt_meta(max_nodes, 'N').
cpop_team:opt_help(max_nodes, "the planners' search budget per repair (default 400)").

cpop_team:opt_type(controller_nice, controller_nice, integer).
cpop_team:opt_meta(controller_nice, 'N').
cpop_team:opt_help(controller_nice, "the controller thread's OS nice value (negative: ahead \c
                                     of other processes; needs CAP_SYS_NICE)").

cpop_team:opt_type(controller_realtime, controller_realtime, between(0, 99)).
cpop_team:opt_meta(controller_realtime, 'P').
cpop_team:opt_help(controller_realtime, "run the controller thread SCHED_FIFO at priority P \c
                                         (1..99; default 0: time-shared; needs CAP_SYS_NICE)").

cpop_team:opt_type(stats, stats, file).
cpop_team:opt_help(stats, "write the team's statistics as JSON to FILE at the end").

cpop_team:opt_type(annotate, annotate, boolean).
cpop_team:opt_help(annotate, "send the simulator what each robot intends and the next steps \c
                              of its plan, for viewers and replays (default on for the \c
                              deliberative strategy; --no-annotate: off)").

cpop_team:opt_type(curve_dir, curve_dir, file(exist)).
cpop_team:opt_meta(curve_dir, 'DIR').
cpop_team:opt_help(curve_dir, "authenticated play (ZeroMQ CURVE) against `sim serve --curve-dir`: \c
                               the side's key pair DIR/SIDE.key_secret, the simulator's \c
                               public key DIR/server.key").

%   bin/cpop match

cpop_match:opt_help(help(header),
                    "Play a whole match: the simulator and both teams; print the score, the\n\c
                     replay and result paths, and each team's statistics.\n").

cpop_match:opt_type(blue, blue, oneof([deliberative, rakiduam, reactive, simple, idle, chase])).
cpop_match:opt_meta(blue, 'T').
cpop_match:opt_help(blue, "deliberative (default), rakiduam, reactive (Rakiduam 2007's \c
                           rules too), simple, idle or chase").

cpop_match:opt_type(yellow, yellow, oneof([deliberative, rakiduam, reactive, simple, idle, chase])).
cpop_match:opt_meta(yellow, 'T').
cpop_match:opt_help(yellow, "deliberative, rakiduam, reactive (default), simple, idle or chase").

cpop_match:opt_type(fallback, fallback, oneof([rakiduam, simple])).
cpop_match:opt_meta(fallback, 'F').
cpop_match:opt_help(fallback, "the deliberative teams' fallback: rakiduam (default) or simple").

cpop_match:opt_type(seed, seed, integer).
cpop_match:opt_meta(seed, 'N').
cpop_match:opt_help(seed, "the simulator's seed (default 1)").

cpop_match:opt_type(duration, duration, number).
cpop_match:opt_meta(duration, 'S').
cpop_match:opt_help(duration, "sim seconds, two halves (default 120)").

cpop_match:opt_type(sync, sync, boolean).
cpop_match:opt_help(sync, "lockstep with synchronous teams (default when headless)").

cpop_match:opt_type(async, async, boolean).
cpop_match:opt_help(async, "lockstep off: real time, asynchronous teams").

cpop_match:opt_type(view, view, boolean).
cpop_match:opt_help(view, "a window, in real time (default when $DISPLAY is set)").

cpop_match:opt_type(record, record, file).
cpop_match:opt_help(record, "render to an animated GIF (default out/match-SEED.gif when \c
                             headless; none: no recording)").

cpop_match:opt_type(result, result, file).
cpop_match:opt_help(result, "the result file (default out/result-SEED.json)").

cpop_match:opt_type(league, league, oneof([middle, small])).
cpop_match:opt_meta(league, 'L').
cpop_match:opt_help(league, "middle (5 v 5, default) or small (3 v 3)").

cpop_match:opt_type(rules, rules, oneof([fira, basic])).
cpop_match:opt_meta(rules, 'R').
cpop_match:opt_help(rules, "the referee: fira (default; goal kicks and penalty kicks for \c
                            crowded goal and penalty areas) or basic").

cpop_match:opt_type(max_nodes, max_nodes, nonneg).
cpop_match:opt_meta(max_nodes, 'N').
cpop_match:opt_help(max_nodes, "the planners' search budget per repair").

cpop_match:opt_type(controller_nice, controller_nice, integer).
cpop_match:opt_meta(controller_nice, 'N').
cpop_match:opt_help(controller_nice, "the Prolog teams' controller threads' nice value").

cpop_match:opt_type(controller_realtime, controller_realtime, between(0, 99)).
cpop_match:opt_meta(controller_realtime, 'P').
cpop_match:opt_help(controller_realtime, "the Prolog teams' controller threads run SCHED_FIFO \c
                                          at priority P (default 0: time-shared)").

cpop_match:opt_type(annotate, annotate, boolean).
cpop_match:opt_help(annotate, "the deliberative teams annotate their plans for the window and \c
                               the replay (default on; --no-annotate: off)").

cpop_match:opt_type(curve_dir, curve_dir, file(exist)).
cpop_match:opt_meta(curve_dir, 'DIR').
cpop_match:opt_help(curve_dir, "authenticated play (ZeroMQ CURVE): the simulator serves with \c
                                the keys of DIR (`bin/cpop sim keys DIR` writes them) and \c
                                each Prolog team plays with its side's pair").

cpop_match:opt_type(quiet, quiet, boolean).
cpop_match:opt_help(quiet, "print only the score line").

                 /*******************************
                 *             TEAM             *
                 *******************************/

%   Play the team the flags describe, until the match ends.
team_command(Flags) :-
    (   option(side(Side), Flags)
    ->  true
    ;   usage_error("--side blue|yellow is required", [])
    ),
    team_options(Flags, Options),
    team_run(Side, [exit_at_end(true)|Options]).

team_options(Flags, Options) :-
    findall(O,
            ( member(F, Flags),
              team_option(F, O)
            ),
            Options).

team_option(strategy(S), strategy(S)).
team_option(fallback(F), fallback(F)).
team_option(endpoint(E), endpoint(E)).
team_option(name(N), name(N)).
team_option(sync(B), sync(B)).
team_option(max_nodes(N), max_nodes(N)).
team_option(stats(F), stats_file(F)).
team_option(controller_nice(N), controller_nice(N)).
team_option(controller_realtime(P), controller_realtime(P)).
team_option(curve_dir(D), curve_dir(D)).
team_option(annotate(B), annotate(B)).

                 /*******************************
                 *            MATCH             *
                 *******************************/

match_command(Flags) :-
    (   option(duration(D), Flags),
        D =< 0
    ->  usage_error("--duration must be a positive number, not ~w", [D])
    ;   true
    ),
    on_signal(int, _, interrupted),
    on_signal(term, _, interrupted),
    play_match(Flags, Result),
    (   option(quiet(true), Flags)
    ->  print_score(Result)
    ;   print_match(Result)
    ).

%!  play_match(+Options, -Result) is det.
%
%   Play one match (options as the flags of `bin/cpop match`, as terms:
%   blue(T), yellow(T), seed(N), duration(S), sync(true), async(true),
%   view(true), record(F), result(F), league(L), rules(R), max_nodes(N),
%   fallback(F), curve_dir(Dir), annotate(Bool)). Result is a dict: the
%   simulator's result (score, events, ...) plus `teams`, the statistics
%   of each Prolog team, and the paths used. All processes started are
%   stopped before it returns.
%
%   @error type_error(list, Options) if Options is not a list.

play_match(Options, Result) :-
    must_be(list, Options),
    top_dir(Top),
    option(blue(Blue), Options, deliberative),
    option(yellow(Yellow), Options, reactive),
    option(seed(Seed), Options, 1),
    option(duration(Duration), Options, 120),
    option(league(League), Options, middle),
    option(rules(Rules), Options, fira),
    (   option(view(true), Options)
    ->  View = true
    ;   option(record(_), Options)
    ->  View = false
    ;   getenv('DISPLAY', D), D \== ''
    ->  View = true
    ;   View = false
    ),
    (   option(async(true), Options)
    ->  Sync = false
    ;   option(sync(true), Options)
    ->  Sync = true
    ;   View == true
    ->  Sync = false
    ;   Sync = true
    ),
    directory_file_path(Top, out, OutDir),
    make_directory_path(OutDir),
    format(atom(DefResult), '~w/result-~w.json', [OutDir, Seed]),
    option(result(ResultFile), Options, DefResult),
    (   option(record(Record), Options)
    ->  true
    ;   View == false
    ->  format(atom(Record), '~w/match-~w.gif', [OutDir, Seed])
    ;   Record = none
    ),
    Ctx = match{top:Top, blue:Blue, yellow:Yellow, seed:Seed,
                duration:Duration, league:League, rules:Rules, view:View, sync:Sync,
                record:Record, result:ResultFile, out:OutDir,
                options:Options},
    setup_call_cleanup(
        true,
        run_match(Ctx, Result),
        stop_started).

%   The processes started, recorded as they start: on an exception the
%   bindings of the match are undone, the record is not.
:- dynamic started/1.

started_process(Pid) :-
    assertz(started(Pid)).

stop_started :-
    forall(retract(started(Pid)), kill_wait(Pid)).

run_match(Ctx, Result) :-
    start_simulator(Ctx, Sim, Endpoint),
    findall(Side-Strategy,
            ( member(Side, [blue, yellow]),
              get_dict(Side, Ctx, Strategy),
              prolog_strategy(Strategy)
            ),
            PrologSides),
    maplist(start_team(Ctx, Endpoint), PrologSides, TeamProcs),
    wait_simulator(Ctx, Sim, TeamProcs),
    maplist(wait_team, TeamProcs),
    read_json_file(Ctx.result, SimResult),
    findall(Side-Stats,
            ( member(team(Side, _, StatsFile), TeamProcs),
              (   exists_file(StatsFile)
              ->  read_json_file(StatsFile, Stats),
                  delete_file(StatsFile)        % now part of the result file
              ;   Stats = _{error:"the team wrote no statistics"}
              )
            ),
            TeamStats),
    dict_pairs(Teams, teams, TeamStats),
    Result = SimResult.put(_{prolog_teams:Teams, record:Ctx.record,
                             result_file:Ctx.result,
                             blue_strategy:Ctx.blue,
                             yellow_strategy:Ctx.yellow}),
    % one file says it all: the simulator's result and the teams' own
    setup_call_cleanup(
        open(Ctx.result, write, Out, [encoding(utf8)]),
        json_write_dict(Out, Result, [width(0)]),
        close(Out)).

read_json_file(File, Dict) :-
    setup_call_cleanup(
        open(File, read, In, [encoding(utf8)]),
        json_read_dict(In, Dict),
        close(In)).

python(Ctx, Python) :-
    directory_file_path(Ctx.top, '.venv/bin/python', Python).

start_simulator(Ctx, sim(Pid, Out), Endpoint) :-
    python(Ctx, Python),
    directory_file_path(Ctx.top, sim, SimDir),
    side_arg(Ctx.blue, BlueArg),
    side_arg(Ctx.yellow, YellowArg),
    (   Ctx.view == true
    ->  Mode = realtime
    ;   Ctx.sync == true
    ->  Mode = lockstep
    ;   Mode = realtime
    ),
    format(atom(Seed), '~w', [Ctx.seed]),
    format(atom(Duration), '~w', [Ctx.duration]),
    Args0 = ['-m', soccersim, serve, '--port', '0', '--mode', Mode,
             '--seed', Seed, '--duration', Duration,
             '--league', Ctx.league, '--rules', Ctx.rules,
             '--blue', BlueArg, '--yellow', YellowArg,
             '--result', Ctx.result, '--quiet',
             '--frame-timeout', '2', '--start-timeout', '30'],
    (   Ctx.view == true
    ->  append(Args0, ['--view'], Args1)
    ;   Args1 = Args0
    ),
    (   Ctx.record == none
    ->  Args2 = Args1
    ;   append(Args1, ['--record', Ctx.record], Args2)
    ),
    (   option(curve_dir(Dir), Ctx.options)
    ->  append(Args2, ['--curve-dir', Dir], Args)
    ;   Args = Args2
    ),
    process_create(Python, Args,
                   [ stdout(pipe(Out)), process(Pid),
                     environment(['PYTHONPATH'=SimDir])
                   ]),
    started_process(Pid),
    read_ready(Out, Endpoint).

prolog_strategy(deliberative).
prolog_strategy(rakiduam).
prolog_strategy(reactive).
prolog_strategy(simple).

side_arg(Strategy, external) :-
    prolog_strategy(Strategy).
side_arg(idle, idle).
side_arg(chase, chase).

read_ready(Out, Endpoint) :-
    read_line_to_string(Out, Line),
    (   Line == end_of_file
    ->  throw(error(simulator_failed(no_ready_line), _))
    ;   split_string(Line, " ", "", ["READY", E|_])
    ->  atom_string(Endpoint, E)
    ;   read_ready(Out, Endpoint)
    ).

start_team(Ctx, Endpoint, Side-Strategy, team(Side, Pid, StatsFile)) :-
    current_prolog_flag(pid, Me),
    format(atom(StatsFile), '~w/team-~w-~w-~w.json', [Ctx.out, Side, Ctx.seed, Me]),
    (   exists_file(StatsFile)
    ->  delete_file(StatsFile)
    ;   true
    ),
    directory_file_path(Ctx.top, 'pl/match.pl', Script),
    Args0 = [Script, team, '--side', Side, '--strategy', Strategy,
             '--endpoint', Endpoint, '--stats', StatsFile],
    (   Ctx.sync == true
    ->  append(Args0, ['--sync'], Args1)
    ;   Args1 = Args0
    ),
    Options = Ctx.options,
    findall(Arg,
            ( passed_to_team(Name, Flag),
              Option =.. [Name, Value],
              option(Option, Options),
              flag_args(Flag, Value, FlagArgs),
              member(Arg, FlagArgs)
            ),
            Passed),
    append(Args1, Passed, Args),
    process_create(path(swipl), ['-O', '-g', 'match:main', '-t', 'halt(1)'|Args],
                   [process(Pid)]),
    started_process(Pid).

%   The options of `match` handed on to each team process, with the
%   team's flag for them.
passed_to_team(max_nodes, '--max-nodes').
passed_to_team(fallback, '--fallback').
passed_to_team(controller_nice, '--controller-nice').
passed_to_team(controller_realtime, '--controller-realtime').
passed_to_team(curve_dir, '--curve-dir').
passed_to_team(annotate, '--annotate').

%   A flag and its value as arguments: a boolean in one (library(main)
%   reads a word after a boolean flag as an argument of its own).
flag_args(Flag, Value, Args) :-
    (   memberchk(Value, [true, false])
    ->  format(atom(Arg), '~w=~w', [Flag, Value]),
        Args = [Arg]
    ;   format(atom(V), '~w', [Value]),
        Args = [Flag, V]
    ).

%   The simulator ends the match by itself; a team that crashed makes it
%   wait for that side only up to its frame time-out, so the match goes on.
%   The simulator's output is drained by a thread of its own, so the
%   main thread only ever waits in short slices and a signal (Ctrl-C)
%   reaches it at once.
wait_simulator(_Ctx, sim(Pid, Out), _Teams) :-
    thread_create(read_string(Out, _, _), Drain, []),
    wait_process(Pid, Status),
    thread_join(Drain, _),
    (   Status == exit(0)
    ->  true
    ;   throw(error(simulator_failed(Status), _))
    ).

wait_process(Pid, Status) :-
    (   process_wait(Pid, Status0, [timeout(0.2)]),
        Status0 \== timeout
    ->  Status = Status0
    ;   wait_process(Pid, Status)
    ).

wait_team(team(Side, Pid, _)) :-
    process_wait(Pid, Status, [timeout(10)]),
    (   Status == exit(0)
    ->  true
    ;   print_message(warning, format("team ~w ended with ~p", [Side, Status]))
    ).

kill_wait(Pid) :-
    (   catch(process_wait(Pid, _, [timeout(0)]), _, fail)
    ->  true
    ;   catch(process_kill(Pid, term), _, true),
        (   catch(process_wait(Pid, _, [timeout(3)]), _, fail)
        ->  true
        ;   catch(process_kill(Pid, kill), _, true),
            catch(process_wait(Pid, _, [timeout(3)]), _, true)
        )
    ).

                 /*******************************
                 *            REPORT            *
                 *******************************/

print_score(R) :-
    Score = R.score,
    format("score: blue (~w) ~w - ~w yellow (~w)~n",
           [R.blue_strategy, Score.blue, Score.yellow, R.yellow_strategy]).

print_match(R) :-
    print_score(R),
    format("~w s of sim time in ~w s of wall time (~w mode, ~w rules)~n",
           [R.sim_time_s, R.wall_time_s, R.mode, R.rules]),
    (   R.record == none
    ->  true
    ;   format("replay: ~w~n", [R.record])
    ),
    format("result: ~w~n", [R.result_file]),
    dict_pairs(R.prolog_teams, _, Teams),
    forall(member(Side-S, Teams), print_team(Side, S)).

print_team(Side, S) :-
    (   get_dict(commands, S, _)
    ->  format("~w (~w): ~w commands, ~w frames skipped, ~w actions executed, ~w holds, ~w fallbacks to reactive~n",
               [Side, S.strategy, S.commands, S.frames_skipped,
                S.actions_executed, S.holds, S.fallbacks]),
        format("  frame-to-command latency p50 ~3f ms, p99 ~3f ms~n",
               [S.latency_ms_p50, S.latency_ms_p99]),
        (   get_dict(field_players, S, F),
            F.robot_frames > 0
        ->  Executed is 100*F.executed_plans/F.robot_frames,
            Holds is 100*F.holds/F.robot_frames,
            Fallbacks is 100*F.fallbacks/F.robot_frames,
            format("  field players' robot-frames: ~w, ~1f % executed plans, ~1f % holding a goal's cell, ~1f % fallback~n",
                   [F.robot_frames, Executed, Holds, Fallbacks])
        ;   true
        ),
        (   get_dict(planners, S, Ps),
            get_dict(total, Ps, P)
        ->  format("  planners: ~w cycles, ~w plans found, ~w actions, ~w noops, ~w replans, ~w restarts~n",
                   [P.cycles, P.plans, P.actions, P.noops, P.replans, P.restarts]),
            format("  planner cycle time p50 ~3f ms, p99 ~3f ms~n",
                   [P.cycle_ms_p50, P.cycle_ms_p99])
        ;   true
        )
    ;   format("~w: ~p~n", [Side, S])
    ).

prolog:error_message(simulator_failed(Why)) -->
    [ 'the simulator failed: ~p'-[Why] ].


