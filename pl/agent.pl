:- module(agent,
          [ planner_start/3,            % +Id, +Domain, +Options
            planner_post/2,             % +Id, +Perception
            planner_take_action/2,      % +Id, -Action
            planner_wait_action/3,      % +Id, +TimeoutSeconds, -Action
            planner_step/4,             % +Id, +Perception, -Action, +Options
            planner_add_goals/2,        % +Id, +Goals
            planner_current_plan/2,     % +Id, -Plan
            planner_status/2,           % +Id, -Status
            planner_stop/1,             % +Id
            current_planner/1,          % ?Id
            agent_run/1                 % +Options
          ]).
:- use_module(continuouspop,
              [ continuouspop_init/2, continuouspop/2, empty_plan/1, add_goals/1,
                plan_goals/2
              ]).
:- use_module(library(option), [option/2, option/3, select_option/4]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2, permission_error/3]).
:- use_module(library(debug), [debug/3]).
:- use_module(library(apply), [maplist/2, maplist/3]).

/** <module> Agent threads: a controller and its continuous planners

The edge where threads and queues live (DESIGN.md: the controller never
waits on a planner).  A *planner* is a thread running the continuous
planner (continuouspop.pl) on its own beliefs, fed through two message
queues:

  - the perception queue holds at most ONE perception: planner_post/2
    replaces a pending one (the newest wins; a planner that falls behind
    skips stale states instead of working through a backlog);
  - the action queue holds the planner's newest answer, `action(Seq,
    Action)`, Seq the sequence number of the perception it answers.

Goals given at run time (planner_add_goals/2) travel on a third queue and
join the plan at the planner's next cycle.  One controller can drive
several planners (one per robot), each named by an Id of the caller's
choice:

  - planner_start(+Id, +Domain, +Options) starts one;
  - planner_post(+Id, +Perception) and planner_take_action(+Id, -Action)
    are the asynchronous pair: post the newest state, take whatever the
    planner has left (never blocking; fails when there is nothing new);
  - planner_wait_action(+Id, +Timeout, -Action) waits at most Timeout;
  - planner_step(+Id, +Perception, -Action, +Options) is the lockstep
    call: post the perception and wait for the answer to exactly that
    perception; with a node budget (max_nodes) instead of a time limit
    the answers do not depend on the machine's speed;
  - planner_current_plan/2, planner_status/2, planner_stop/1.

A planner whose cycle throws is logged with print_message/2 and
restarted with a fresh plan (its goals kept); a perception it was
answering gets `noop`, so a lockstep caller is never left waiting.  The
controller keeps running meanwhile.

agent_run/1 is the generic two-thread agent: the calling thread is the
controller, cycling at a fixed period, executing the planner's action or,
when there is none in time, the caller's fallback (the paper's "continue
with a reactive strategy").
*/

:- meta_predicate
    planner_start(+, +, :),
    agent_run(:).

:- dynamic
    planner_record/5,                   % Id, Thread, PerceptionQ, ActionQ, GoalQ
    planner_plan/2,                     % Id, Plan
    planner_stats/2,                    % Id, stats(...)
    planner_seq/2.                      % Id, LastPostedSeq

%!  planner_start(+Id, +Domain, +Options) is det.
%
%   Start a planner thread for Domain.  Options are those of
%   continuouspop_init/2 (goals/1, goal_source/1, max_nodes/1,
%   time_limit/1) and depth(DB), the depth bound (default 12).
%
%   @error permission_error(create, planner, Id) if Id is running.
%   @error existence_error(module, Domain) if Domain is not loaded.

planner_start(Id, Domain, M:Options) :-
    must_be(ground, Id),
    must_be(atom, Domain),
    must_be(list, Options),
    (   current_module(Domain)
    ->  true
    ;   existence_error(module, Domain)
    ),
    (   planner_record(Id, _, _, _, _)
    ->  permission_error(create, planner, Id)
    ;   true
    ),
    option(depth(DB), Options, 12),
    must_be(nonneg, DB),
    qualify_options(Options, M, Options1),
    message_queue_create(PQ),
    message_queue_create(AQ),
    message_queue_create(GQ),
    retractall(planner_plan(Id, _)),
    retractall(planner_stats(Id, _)),
    retractall(planner_seq(Id, _)),
    empty_plan(Empty),
    assertz(planner_plan(Id, Empty)),
    assertz(planner_stats(Id, stats(0, 0, 0, 0, 0, 0, 0.0, 0.0))),
    assertz(planner_seq(Id, 0)),
    thread_create(planner_main(Id, Domain, DB, Options1, PQ, AQ, GQ), Thread, []),
    assertz(planner_record(Id, Thread, PQ, AQ, GQ)).

qualify_options([], _, []).
qualify_options([O|Os], M, [Q|Qs]) :-
    (   O = goal_source(G)
    ->  Q = goal_source(M:G)
    ;   Q = O
    ),
    qualify_options(Os, M, Qs).

planner(Id, Thread, PQ, AQ, GQ) :-
    (   planner_record(Id, Thread, PQ, AQ, GQ)
    ->  true
    ;   existence_error(planner, Id)
    ).

%!  current_planner(?Id) is nondet.
%
%   Id names a running planner.

current_planner(Id) :-
    planner_record(Id, _, _, _, _).

%!  planner_post(+Id, +Perception) is det.
%
%   Perception (a list of ground atoms, the whole current state) becomes
%   the planner's next input, replacing one it has not taken yet.
%
%   @error existence_error(planner, Id) if there is no such planner.

planner_post(Id, Perception) :-
    post_perception(Id, Perception, _).

post_perception(Id, Perception, Seq) :-
    planner(Id, _, PQ, _, _),
    with_mutex(cpop_agent,
               (   retract(planner_seq(Id, Seq0)),
                   Seq is Seq0 + 1,
                   assertz(planner_seq(Id, Seq)),
                   replace_message(PQ, perception(Seq, Perception))
               )).

%   A queue of one: drop what is pending, then send.
replace_message(Q, Message) :-
    (   thread_get_message(Q, _, [timeout(0)])
    ->  replace_message(Q, Message)
    ;   thread_send_message(Q, Message)
    ).

%!  planner_take_action(+Id, -Action) is semidet.
%
%   Action is the planner's newest answer not taken yet (possibly
%   `noop`).  Fails at once if there is none.

planner_take_action(Id, Action) :-
    planner(Id, _, _, AQ, _),
    newest_action(AQ, 0, Action).

%!  planner_wait_action(+Id, +Timeout, -Action) is semidet.
%
%   As planner_take_action/2, waiting up to Timeout seconds for an
%   answer.

planner_wait_action(Id, Timeout, Action) :-
    must_be_seconds(Timeout),
    planner(Id, _, _, AQ, _),
    newest_action(AQ, Timeout, Action).

must_be_seconds(S) :-
    must_be(number, S),
    (   S >= 0
    ->  true
    ;   domain_error(non_negative_seconds, S)
    ).

newest_action(AQ, Timeout, Action) :-
    thread_get_message(AQ, action(_, A0), [timeout(Timeout)]),
    newer_action(AQ, A0, Action).

newer_action(AQ, A0, Action) :-
    (   thread_get_message(AQ, action(_, A1), [timeout(0)])
    ->  newer_action(AQ, A1, Action)
    ;   Action = A0
    ).

%!  planner_step(+Id, +Perception, -Action, +Options) is semidet.
%
%   Lockstep: post Perception and wait for the answer to it (answers to
%   earlier perceptions are discarded).  Options: timeout(Seconds)
%   (default none); fails if it passes.

planner_step(Id, Perception, Action, Options) :-
    option(timeout(Timeout), Options, infinite),
    planner(Id, _, _, AQ, _),
    post_perception(Id, Perception, Seq),
    (   Timeout == infinite
    ->  Deadline = infinite
    ;   get_time(Now),
        Deadline is Now + Timeout
    ),
    answer_to(AQ, Seq, Deadline, Action).

answer_to(AQ, Seq, Deadline, Action) :-
    (   Deadline == infinite
    ->  thread_get_message(AQ, action(S, A))
    ;   get_time(Now),
        Left is max(0, Deadline - Now),
        thread_get_message(AQ, action(S, A), [timeout(Left)])
    ),
    (   S == Seq
    ->  Action = A
    ;   answer_to(AQ, Seq, Deadline, Action)
    ).

%!  planner_add_goals(+Id, +Goals) is det.
%
%   Goals join the planner's plan at its next cycle.

planner_add_goals(Id, Goals) :-
    must_be(list, Goals),
    planner(Id, _, _, _, GQ),
    thread_send_message(GQ, goals(Goals)).

%!  planner_current_plan(+Id, -Plan) is det.
%
%   Plan is the planner's plan after its latest cycle.

planner_current_plan(Id, Plan) :-
    planner(Id, _, _, _, _),
    planner_plan(Id, Plan).

%!  planner_status(+Id, -Status) is det.
%
%   Status is a dict with keys cycles, plans (cycles whose repair
%   succeeded), actions, noops, replans (failed repairs), restarts,
%   cycle_mean_s and cycle_max_s.

planner_status(Id, Status) :-
    planner(Id, _, _, _, _),
    planner_stats(Id, stats(Cycles, Plans, Actions, Noops, Replans, Restarts,
                            Total, Max)),
    (   Cycles > 0
    ->  Mean is Total / Cycles
    ;   Mean = 0.0
    ),
    Status = planner_status{cycles: Cycles, plans: Plans, actions: Actions,
                            noops: Noops, replans: Replans, restarts: Restarts,
                            cycle_mean_s: Mean, cycle_max_s: Max}.

%!  planner_stop(+Id) is det.
%
%   Stop the planner after its current cycle, wait for its thread and
%   free its queues.

planner_stop(Id) :-
    planner(Id, Thread, PQ, AQ, GQ),
    replace_message(PQ, stop),
    thread_join(Thread, _),
    retractall(planner_record(Id, _, _, _, _)),
    maplist(message_queue_destroy, [PQ, AQ, GQ]),
    retractall(planner_plan(Id, _)),
    retractall(planner_stats(Id, _)),
    retractall(planner_seq(Id, _)).

                 /*******************************
                 *        PLANNER THREAD        *
                 *******************************/

:- thread_local
    in_flight/1.                        % Seq of the perception being answered

planner_main(Id, Domain, DB, Options, PQ, AQ, GQ) :-
    continuouspop_init(Domain,
                       [ perceive(next_perception(PQ, GQ)),
                         execute(publish(Id, AQ))
                       | Options
                       ]),
    planner_loop(Id, DB, AQ).

planner_loop(Id, DB, AQ) :-
    empty_plan(Plan0),
    catch(continuouspop(Plan0, DB), E, true),
    (   var(E)
    ->  true
    ;   print_message(error, cpop_planner_restarted(Id, E)),
        update_stats(Id, restart, 0),
        (   retract(in_flight(Seq))
        ->  thread_send_message(AQ, action(Seq, noop))
        ;   true
        ),
        planner_plan(Id, Plan),
        plan_goals(Plan, Goals),
        add_goals(Goals),
        planner_loop(Id, DB, AQ)
    ).

%   The perceive hook of continuouspop/2: block for the next perception,
%   taking run-time goals first; `stop` ends the loop.
next_perception(PQ, GQ, Percepts) :-
    thread_get_message(PQ, Message),
    forall(thread_get_message(GQ, goals(Goals), [timeout(0)]),
           add_goals(Goals)),
    Message = perception(Seq, Percepts),
    retractall(in_flight(_)),
    assertz(in_flight(Seq)),
    get_time(T0),
    nb_setval(cpop_cycle_start, T0).

%   The execute hook: answer the perception and publish the plan.
publish(Id, AQ, Action, Plan, Outcome) :-
    retract(in_flight(Seq)),
    get_time(T1),
    nb_getval(cpop_cycle_start, T0),
    Elapsed is T1 - T0,
    (   Action == noop
    ->  Kind = noop
    ;   Kind = action
    ),
    update_stats(Id, Outcome, 0),
    update_stats(Id, Kind, Elapsed),
    with_mutex(cpop_agent,
               (   retractall(planner_plan(Id, _)),
                   assertz(planner_plan(Id, Plan))
               )),
    thread_send_message(AQ, action(Seq, Action)).

update_stats(Id, Event, Elapsed) :-
    with_mutex(cpop_agent,
               (   retract(planner_stats(Id, S0)),
                   stats_event(Event, Elapsed, S0, S),
                   assertz(planner_stats(Id, S))
               )).

stats_event(restart, _, stats(C, P, A, N, R, X, T, M), stats(C, P, A, N, R, X1, T, M)) :-
    X1 is X + 1.
stats_event(replan, _, stats(C, P, A, N, R, X, T, M), stats(C, P, A, N, R1, X, T, M)) :-
    R1 is R + 1.
stats_event(planned, _, stats(C, P, A, N, R, X, T, M), stats(C, P1, A, N, R, X, T, M)) :-
    P1 is P + 1.
stats_event(action, E, stats(C, P, A, N, R, X, T, M), stats(C1, P, A1, N, R, X, T1, M1)) :-
    C1 is C + 1,
    A1 is A + 1,
    T1 is T + E,
    M1 is max(M, E).
stats_event(noop, E, stats(C, P, A, N, R, X, T, M), stats(C1, P, A, N1, R, X, T1, M1)) :-
    C1 is C + 1,
    N1 is N + 1,
    T1 is T + E,
    M1 is max(M, E).

                 /*******************************
                 *          AGENT LOOP          *
                 *******************************/

%!  agent_run(+Options) is det.
%
%   A two-thread agent: a planner thread for the domain, and the calling
%   thread as controller.  Each cycle the controller calls
%   `call(Perceive, Percepts)` (it fails or gives `stop` to end the run),
%   posts Percepts, waits at most Cycle seconds for the planner's action
%   and, with none, calls `call(Fallback, Percepts, Action)`; then
%   `call(Execute, Action)`.  Options:
%
%     - domain(+Domain), perceive(:Perceive), execute(:Execute),
%       fallback(:Fallback) (required);
%     - cycle(+Seconds) (default 0.1), max_cycles(+N) (default none);
%     - the planner options of planner_start/3.
%
%   The planner is stopped when the run ends, however it ends.

agent_run(M:Options) :-
    must_be(list, Options),
    maplist(required_option(Options), [domain, perceive, execute, fallback]),
    select_option(domain(Domain), Options, Options1),
    select_option(perceive(Perceive), Options1, Options2),
    select_option(execute(Execute), Options2, Options3),
    select_option(fallback(Fallback), Options3, Options4),
    select_option(cycle(Cycle), Options4, Options5, 0.1),
    must_be_seconds(Cycle),
    select_option(max_cycles(MaxCycles), Options5, PlannerOptions, infinite),
    gensym(cpop_agent_, Id),
    setup_call_cleanup(
        planner_start(Id, Domain, M:PlannerOptions),
        controller_loop(Id, M:Perceive, M:Execute, M:Fallback, Cycle, MaxCycles, 0),
        planner_stop(Id)).

required_option(Options, Name) :-
    Term =.. [Name, _],
    (   option(Term, Options)
    ->  true
    ;   existence_error(option, Name)
    ).

controller_loop(Id, Perceive, Execute, Fallback, Cycle, MaxCycles, N) :-
    (   MaxCycles \== infinite,
        N >= MaxCycles
    ->  true
    ;   call(Perceive, Percepts),
        Percepts \== stop
    ->  get_time(T0),
        planner_post(Id, Percepts),
        (   planner_wait_action(Id, Cycle, Action0),
            Action0 \== noop
        ->  Action = Action0,
            debug(cpop(agent), 'planned action ~p', [Action])
        ;   call(Fallback, Percepts, Action),
            debug(cpop(agent), 'fallback action ~p', [Action])
        ),
        call(Execute, Action),
        get_time(T1),
        Rest is Cycle - (T1 - T0),
        (   Rest > 0
        ->  sleep(Rest)
        ;   true
        ),
        N1 is N + 1,
        controller_loop(Id, Perceive, Execute, Fallback, Cycle, MaxCycles, N1)
    ;   true
    ).

:- multifile prolog:message//1.

prolog:message(cpop_planner_restarted(Id, E)) -->
    [ 'cpop planner ~p failed and is restarted: '-[Id] ],
    prolog:translate_message(E).
