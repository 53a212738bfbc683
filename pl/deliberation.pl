:- module(deliberation,
          [ deliberation_start/3,       % +Side, +Names, +Options
            deliberation_post/6,        % +Side, +Seq, +Beliefs, +Desires, +Busy, -Posted
            deliberation_actions/5,     % +Side, +Sync, +Seq, +Posted, -Actions
            deliberation_add_goal/3,    % +Side, +Name, +Goal
            deliberation_plan/3,        % +Side, +Name, -Plan
            deliberation_stop/1,        % +Side
            deliberation_status/2,      % +Side, -Status
            deliberation_kill/2,        % +Side, +Name
            percentiles/3               % +Samples, -P50, -P99
          ]).
:- encoding(utf8).
:- set_prolog_flag(optimise, true).  % compiled arithmetic: every frame counts
:- use_module(library(lists), [member/2, nth0/3, sum_list/2]).
:- use_module(library(apply), [maplist/2, maplist/3, foldl/4, include/3]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [existence_error/2]).
:- use_module(library(debug), [debug/3]).
:- use_module(continuouspop, [continuouspop_init/2, update_effects/1,
                              remove_flaw/5, empty_plan/1, add_goals/1,
                              plan_goals/2]).
:- use_module(representation, [situation_waypoints/4, set_waypoints/2]).

/** <module> The team's planners: one continuous-POP thread per player

Every deliberating robot has a planner thread running the paper's loop
(continuouspop.pl) on the soccer domain (representation.pl). The
controller (team.pl) posts each planner the newest perception, tagged
with the frame's sequence number, together with the goal goalgen.pl
chose for that robot: the planner's goal source. The planner's mailbox
holds one perception: posting drops one the planner has not read yet, so
a slow planner always works on the newest world.

Each cycle a planner sets its waypoint map from the perception, makes
the perceived state the effects of Start (update_effects/1) and repairs
its plan with remove_flaw/5. When goalgen's desire for the robot is no
longer a goal of the plan (the situation changed), the plan starts again
from the empty plan, whose goal the source then supplies (a replan).
Goals given by the programmer (add_goal) go first and are kept until
achieved. The answer, an action or `noop`, goes back tagged with the
sequence number.

Asynchronous: the controller takes whatever answers have arrived and
never waits. Synchronous (lockstep): it waits for every living planner's
answer to exactly this frame, and each repair's search is bounded in
nodes (max_nodes), never in seconds, so a match is reproducible.

A planner that raises is logged, its robot plays reactive meanwhile, and
the next post restarts it (planner_restarts in the statistics).
*/

:- dynamic
    planner/4,                  % Side, Name, Thread, Queue
    answers/2,                  % Side, Queue
    last_posted/3,              % Side, Name, Beliefs-Goal
    settled/2,                  % Side, Name: its goal holds, nothing to do
    planner_options/2.          % Side, Options

%!  deliberation_start(+Side, +Names, +Options) is det.
%
%   Start a planner thread for each robot in Names of team Side. Options:
%   max_nodes(N) search budget per repair (default 400), depth(DB) the
%   paper's depth bound (default 8).

deliberation_start(Side, Names, Options) :-
    deliberation_stop(Side),
    message_queue_create(Answers),
    assertz(answers(Side, Answers)),
    assertz(planner_options(Side, Options)),
    forall(member(Name, Names),
           start_planner(Side, Name)).

start_planner(Side, Name) :-
    planner_options(Side, Options),
    answers(Side, Answers),
    message_queue_create(Queue),
    thread_create(planner_main(Side, Name, Queue, Answers, Options), Id,
                  []),
    retractall(planner(Side, Name, _, _)),
    assertz(planner(Side, Name, Id, Queue)).

%!  deliberation_post(+Side, +Seq, +Beliefs, +Desires, +Busy, -Posted) is det.
%
%   Post the planners of Side the perception of frame Seq: to each, the
%   beliefs that bear on its goal (its own cell; for a goal on the ball
%   also the ball, whether it carries it, and the opponents) and its
%   desire from Desires (a list Name-Goal). A planner whose perception is
%   the one it had last, and whose robot (in Busy) is still executing
%   the intention the planner gave, is not posted: at the grain of cells
%   nothing has happened for it to plan about. Posted are the names of
%   those posted. A planner that died is restarted first (and posted
%   next time).

deliberation_post(Side, Seq, Beliefs, Desires, Busy, Posted) :-
    findall(Name,
            ( planner(Side, Name, Id, Queue),
              post_one(Side, Name, Id, Queue, Seq, Beliefs, Desires, Busy)
            ),
            Posted).

post_one(Side, Name, Id, Queue, Seq, Beliefs, Desires, Busy) :-
    (   alive(Id)
    ->  (   memberchk(Name-Goal, Desires)
        ->  true
        ;   Goal = none
        ),
        robot_beliefs(Name, Goal, Beliefs, Own),
        (   last_posted(Side, Name, Own-Goal),
            (   memberchk(Name, Busy)
            ->  true
            ;   settled(Side, Name)
            )
        ->  fail
        ;   retractall(last_posted(Side, Name, _)),
            assertz(last_posted(Side, Name, Own-Goal)),
            replace_perception(Queue, percept(Seq, Own, Goal))
        )
    ;   restart(Side, Name, Id, Queue),
        fail
    ).

replace_perception(Queue, P) :-
    (   thread_get_message(Queue, percept(_, _, _), [timeout(0)])
    ->  true
    ;   true
    ),
    thread_send_message(Queue, P).

alive(Id) :-
    catch(thread_property(Id, status(running)), _, fail).

restart(Side, Name, Id, Queue) :-
    (   catch(thread_property(Id, status(S)), _, S = gone)
    ->  true
    ;   S = gone
    ),
    print_message(warning,
                  format("cpop team ~w: planner of ~w ended (~p); restarting it",
                         [Side, Name, S])),
    catch(thread_join(Id, _), _, true),
    message_queue_destroy(Queue),
    flag(planner_restarts(Side, Name), N, N + 1),
    start_planner(Side, Name).

robot_beliefs(Name, Goal, Beliefs, Own) :-
    (   Goal = waiting_at(_, _)
    ->  include(own_belief(Name, position), Beliefs, Own)
    ;   Goal = carrying(_, _)
    ->  include(own_belief(Name, ball), Beliefs, Own)
    ;   include(own_belief(Name, shot), Beliefs, Own)
    ).

own_belief(Name, _, waiting_at(Name, _)).
own_belief(_, Kind, waiting_at(ball, _)) :-
    Kind \== position.
own_belief(Name, Kind, carrying(Name, ball)) :-
    Kind \== position.
own_belief(_, shot, waiting_at(opp(_), _)).

%!  deliberation_actions(+Side, +Sync, +Seq, +Posted, -Actions) is det.
%
%   Actions is a list Name-Action of the planners' answers. With Sync
%   `true`, wait for the answer to frame Seq of every planner in Posted;
%   otherwise take the newest answers that have arrived, without waiting.

deliberation_actions(Side, Sync, Seq, Posted, Actions) :-
    answers(Side, Q),
    (   Sync == true
    ->  collect_sync(Q, Seq, Posted, Answers)
    ;   findall(Name-(A-O),
                thread_get_message(Q, answer(_, Name, A, O), [timeout(0)]),
                All),
        newest_per_robot(All, Answers)
    ),
    maplist(note_settled(Side), Answers, Actions).

%   A planner that answered noop with its plan complete has nothing to do
%   until its perception changes.
note_settled(Side, Name-(A-O), Name-A) :-
    retractall(settled(Side, Name)),
    (   A == noop,
        O == planned
    ->  assertz(settled(Side, Name))
    ;   true
    ).

%   Each planner answers every perception in order; answers to older
%   frames (a perception replaced while read) are dropped. A planner
%   that dies while the controller waits is given up after a second.
collect_sync(_, _, [], []) :- !.
collect_sync(Q, Seq, Names, Actions) :-
    (   thread_get_message(Q, answer(S, Name, A, O), [timeout(1.0)])
    ->  (   S =:= Seq,
            selectchk(Name, Names, Rest)
        ->  Actions = [Name-(A-O)|Actions1],
            collect_sync(Q, Seq, Rest, Actions1)
        ;   collect_sync(Q, Seq, Names, Actions)
        )
    ;   Actions = []
    ).

newest_per_robot(All, Actions) :-
    foldl([N-A, Acc0, Acc]>>( (selectchk(N-_, Acc0, Acc1) -> true ; Acc1 = Acc0),
                             Acc = [N-A|Acc1] ),
          All, [], Actions).

%!  deliberation_add_goal(+Side, +Name, +Goal) is det.
%
%   Give the planner of Name the programmer's Goal.
%
%   @error existence_error(planner, Name) when Name has no planner.

deliberation_add_goal(Side, Name, Goal) :-
    (   planner(Side, Name, _, Queue)
    ->  thread_send_message(Queue, add_goal(Goal))
    ;   existence_error(planner, Name)
    ).

%!  deliberation_plan(+Side, +Name, -Plan) is det.
%
%   The plan Name's planner holds after its latest cycle (the empty
%   plan when the planner is not alive or does not answer within two
%   seconds). The planner is asked for it: it is not copied out of the
%   thread every cycle, only when someone looks.
%
%   @error existence_error(planner, Name) when Name has no planner.

deliberation_plan(Side, Name, Plan) :-
    (   planner(Side, Name, Id, Queue)
    ->  thread_self(Me),
        (   alive(Id),
            thread_send_message(Queue, plan(Me)),
            thread_get_message(Me, planner_plan(Name, Plan0), [timeout(2)])
        ->  Plan = Plan0
        ;   empty_plan(Plan)
        )
    ;   existence_error(planner, Name)
    ).

%!  deliberation_kill(+Side, +Name) is det.
%
%   Make the planner of Name raise (a fault, for tests): it dies, its
%   robot plays reactive, and it is restarted at the next post.

deliberation_kill(Side, Name) :-
    (   planner(Side, Name, Id, _)
    ->  catch(thread_signal(Id, throw(killed_by_request)), _, true)
    ;   existence_error(planner, Name)
    ).

%!  deliberation_status(+Side, -Status) is det.
%
%   Status is a dict: per robot the planner's statistics (cycles, plans
%   found, actions, noops, replans, restarts, cycle time p50/p99 in ms),
%   and their totals under `total`.

deliberation_status(Side, Status) :-
    findall(Name-S,
            ( planner(Side, Name, Id, Queue),
              planner_stats(Side, Name, Id, Queue, S)
            ),
            Pairs),
    totals(Pairs, Total),
    maplist([N-S0, N-S1]>>del_dict(cycle_ms, S0, _, S1), Pairs, Pairs1),
    dict_pairs(Status0, planners, Pairs1),
    Status = Status0.put(total, Total).

planner_stats(Side, Name, Id, Queue, S) :-
    flag(planner_restarts(Side, Name), R, R),
    thread_self(Me),
    (   alive(Id)
    ->  thread_send_message(Queue, stats(Me)),
        (   thread_get_message(Me, planner_stats(Name, S0), [timeout(2)])
        ->  true
        ;   empty_counts(S0)
        )
    ;   empty_counts(S0)
    ),
    S = S0.put(restarts, R).

empty_counts(_{cycles:0, plans:0, actions:0, noops:0, replans:0,
               cycle_ms:[]}).

totals(Pairs, Total) :-
    pairs_sum(Pairs, cycles, C),
    pairs_sum(Pairs, plans, P),
    pairs_sum(Pairs, actions, A),
    pairs_sum(Pairs, noops, N),
    pairs_sum(Pairs, replans, R),
    pairs_sum(Pairs, restarts, X),
    findall(T, ( member(_-S, Pairs), member(T, S.cycle_ms) ), Times),
    percentiles(Times, P50, P99),
    Total = _{cycles:C, plans:P, actions:A, noops:N, replans:R,
              restarts:X, cycle_ms_p50:P50, cycle_ms_p99:P99}.

pairs_sum(Pairs, Key, Sum) :-
    findall(V, ( member(_-S, Pairs), get_dict(Key, S, V) ), Vs),
    sum_list(Vs, Sum).

%!  percentiles(+Samples, -P50, -P99) is det.
%
%   The median and the 99th percentile of a list of numbers (0.0 for
%   none).

percentiles([], 0.0, 0.0) :- !.
percentiles(Samples, P50, P99) :-
    msort(Samples, Sorted),
    length(Sorted, N),
    I50 is min(N - 1, floor(N*0.5)),
    I99 is min(N - 1, floor(N*0.99)),
    nth0(I50, Sorted, P50),
    nth0(I99, Sorted, P99).

%!  deliberation_stop(+Side) is det.
%
%   Stop and join every planner of Side; free its queues.

deliberation_stop(Side) :-
    forall(retract(planner(Side, _, Id, Queue)),
           (   catch(thread_send_message(Queue, stop), _, true),
               catch(thread_join(Id, _), _, true),
               catch(message_queue_destroy(Queue), _, true)
           )),
    forall(retract(answers(Side, Q)),
           catch(message_queue_destroy(Q), _, true)),
    retractall(last_posted(Side, _, _)),
    retractall(settled(Side, _)),
    retractall(planner_options(Side, _)).

                 /*******************************
                 *        PLANNER THREAD        *
                 *******************************/

:- thread_local desire/1, programmer_goal/1.

planner_main(Side, Name, Queue, Answers, Options) :-
    option(max_nodes(MaxNodes), Options, 400),
    option(depth(DB), Options, 8),
    continuouspop_init(representation,
                       [ goal_source(current_desire),
                         max_nodes(MaxNodes)
                       ]),
    empty_plan(Plan0),
    empty_counts(Counts0),
    planner_loop(Side, Name, Queue, Answers, DB, Plan0, Counts0).

%   The goal source of continuouspop: the newest desire goalgen gave.
current_desire([Goal]) :-
    desire(Goal),
    Goal \== none.

planner_loop(Side, Name, Queue, Answers, DB, Plan0, Counts0) :-
    thread_get_message(Queue, Msg),
    (   Msg == stop
    ->  true
    ;   Msg = stats(From)
    ->  Counts0 = C,
        percentiles(C.cycle_ms, P50, P99),
        del_dict(cycle_ms, C, _, C1),
        S = C1.put(_{cycle_ms_p50:P50, cycle_ms_p99:P99, cycle_ms:C.cycle_ms}),
        thread_send_message(From, planner_stats(Name, S)),
        planner_loop(Side, Name, Queue, Answers, DB, Plan0, Counts0)
    ;   Msg = plan(From)
    ->  thread_send_message(From, planner_plan(Name, Plan0)),
        planner_loop(Side, Name, Queue, Answers, DB, Plan0, Counts0)
    ;   Msg = add_goal(Goal)
    ->  add_goals([Goal]),
        assertz(programmer_goal(Goal)),
        planner_loop(Side, Name, Queue, Answers, DB, Plan0, Counts0)
    ;   Msg = percept(Seq, Beliefs, Goal)
    ->  get_time(T0),
        cycle(Beliefs, Goal, DB, Plan0, Plan, Action, Outcome, Reset),
        get_time(T1),
        Ms is (T1 - T0)*1000,
        thread_send_message(Answers, answer(Seq, Name, Action, Outcome)),
        new_plan(Outcome, Plan0, Plan, Action, New),
        count(Outcome-New, Reset, Action, Ms, Counts0, Counts),
        planner_loop(Side, Name, Queue, Answers, DB, Plan, Counts)
    ;   planner_loop(Side, Name, Queue, Answers, DB, Plan0, Counts0)
    ).

%   One cycle of the paper's loop. A plan that no longer pursues the
%   desire (and holds no programmer's goal) starts afresh.
cycle(Beliefs, Goal, DB, Plan0, Plan, Action, Outcome, Reset) :-
    retractall(desire(_)),
    assertz(desire(Goal)),
    findall(G, programmer_goal(G), Given),
    situation_waypoints(Beliefs, [Goal|Given], Waypoints, Shooting),
    set_waypoints(Waypoints, Shooting),
    update_effects(Beliefs),
    plan_goals(Plan0, Goals),
    (   Goals \== [],
        Goal \== none,
        \+ memberchk(Goal, Goals),
        \+ ( member(G, Goals), programmer_goal(G) )
    ->  empty_plan(Plan1),
        Reset = true
    ;   Plan1 = Plan0,
        Reset = false
    ),
    remove_flaw(Plan1, DB, Plan, Action, Outcome),
    plan_goals(Plan, Left),
    forall(( programmer_goal(G), \+ memberchk(G, Left) ),
           retract(programmer_goal(G))).

%   A plan was found this cycle: the plan, or the action taken out of it,
%   holds a step the previous plan did not have.
new_plan(planned, plan(As0, _, _, _, _), plan(As, _, _, _, _), Action, New) :-
    !,
    (   (   member(act(_, A), As)
        ;   Action \== noop,
            A = Action
        ),
        \+ memberchk(act(_, A), As0)
    ->  New = true
    ;   New = false
    ).
new_plan(_, _, _, _, false).

count(Outcome-New, Reset, Action, Ms, C0, C) :-
    inc(cycles, C0, C1),
    (   New == true
    ->  inc(plans, C1, C2)
    ;   C2 = C1
    ),
    (   ( Outcome == replan ; Reset == true )
    ->  inc(replans, C2, C3)
    ;   C3 = C2
    ),
    (   Action == noop
    ->  inc(noops, C3, C4)
    ;   inc(actions, C3, C4)
    ),
    C = C4.put(cycle_ms, [Ms|C4.cycle_ms]).

inc(Key, C0, C) :-
    V is C0.Key + 1,
    C = C0.put(Key, V).
