:- module(agent,
          [ planner_start/3,            % +Id, +Domain, +Options
            planner_post/2,             % +Id, +Perception
            planner_post/3,             % +Id, +Seq, +Perception
            planner_take_action/2,      % +Id, -Action
            planner_wait_action/3,      % +Id, +TimeoutSeconds, -Action
            planner_step/4,             % +Id, +Perception, -Action, +Options
            planner_answers/4,          % +Queue, +Seq, +Ids, -Answers
            planner_take_answers/2,     % +Queue, -Answers
            planner_add_goals/2,        % +Id, +Goals
            planner_current_plan/2,     % +Id, -Plan
            planner_status/2,           % +Id, -Status
            planner_cycle_times/2,      % +Id, -Milliseconds
            planner_kill/1,             % +Id
            planner_stop/1,             % +Id
            current_planner/1,          % ?Id
            percentiles/3,              % +Samples, -P50, -P99
            thread_nice/1,              % -Nice
            set_thread_nice/1,          % +Nice
            thread_realtime/1,          % -Priority
            set_thread_realtime/1,      % +Priority
            agent_run/1                 % +Options
          ]).
:- use_module(continuouspop,
              [ continuouspop_init/2, continuouspop_cycle/8, empty_plan/1,
                add_goals/1, plan_goals/2
              ]).
:- use_module(library(option), [option/2, option/3, select_option/3,
                                select_option/4]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2, permission_error/3]).
:- use_module(library(debug), [debug/3]).
:- use_module(library(apply), [maplist/2, maplist/3, foldl/4]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).
:- use_module(library(lists), [member/2, nth0/3, selectchk/3]).

%!  thread_nice(-Nice) is det.
%!  set_thread_nice(+Nice) is det.
%
%   The OS nice value (-20..19) of the calling thread alone, from
%   c/cpop_sched.c (setpriority/2 on the thread's tid).  Raising it is
%   always allowed; lowering it needs the privilege (CAP_SYS_NICE).
%
%   @error system_error(setpriority, Message) when the system refuses.
%   @error domain_error(nice_value, Nice) out of -20..19.

%!  thread_realtime(-Priority) is det.
%!  set_thread_realtime(+Priority) is det.
%
%   The real-time scheduling of the calling thread alone, from
%   c/cpop_sched.c: Priority 0 is normal time sharing (SCHED_OTHER),
%   1..99 is SCHED_FIFO at that priority.  A FIFO thread runs as soon as
%   it is runnable, ahead of every time-shared thread of the machine;
%   threads it creates inherit it (planner threads drop it: see
%   planner_start/3).  Setting a priority above 0 needs the privilege
%   (CAP_SYS_NICE or RLIMIT_RTPRIO).
%
%   @error system_error(sched_setscheduler, Message) when the system
%   refuses.
%   @error domain_error(realtime_priority, Priority) out of 0..99.
%
%   The foreign library is loaded on the first call, so the framework
%   loads and plans without build/lib (the top level of pl/cpop.pl);
%   only these four need `make setup`'s build.
%
%   @error existence_error(foreign_library, File) when build/lib has no
%   cpop_sched library (run `make setup`).
thread_nice(Nice) :-
    sched_library,
    cpop_sched:thread_nice(Nice).
set_thread_nice(Nice) :-
    sched_library,
    cpop_sched:set_thread_nice(Nice).
thread_realtime(Priority) :-
    sched_library,
    cpop_sched:thread_realtime(Priority).
set_thread_realtime(Priority) :-
    sched_library,
    cpop_sched:set_thread_realtime(Priority).

:- dynamic sched_library_file/1.

% The foreign predicates live in module cpop_sched, which sees only the
% system predicates (not user's imports of these four wrappers).
:- prolog_load_context(directory, Dir),
   atom_concat(Dir, '/../build/lib/cpop_sched', Sched),
   retractall(sched_library_file(_)),
   assertz(sched_library_file(Sched)),
   set_module(cpop_sched:base(system)).

sched_library :-
    current_predicate(cpop_sched:thread_nice/1),
    !.
sched_library :-
    with_mutex(cpop_sched, load_sched_library).

load_sched_library :-
    current_predicate(cpop_sched:thread_nice/1),
    !.
load_sched_library :-
    sched_library_file(File),
    (   sched_library_present
    ->  load_foreign_library(cpop_sched:File)
    ;   existence_error(foreign_library, File)
    ).

sched_library_present :-
    sched_library_file(File),
    absolute_file_name(File, _, [file_type(executable), access(read),
                                 file_errors(fail)]).

/** <module> Agent threads: a controller and its continuous planners

The edge where threads and queues live: the controller never waits on a
planner.  A *planner* is a thread running the continuous
planner (continuouspop.pl) on its own beliefs.  It reads one message
queue, its mailbox, and answers on an answers queue:

  - the mailbox holds at most ONE perception: a post replaces a pending
    one (the newest wins; a planner that falls behind skips stale states
    instead of working through a backlog); goals given at run time and
    requests (the current plan) queue behind it in order;
  - each answer is `answer(Id, Seq, Action, Outcome)`, Seq the sequence
    number of the perception it answers, Outcome `planned` or `replan`
    (no plan in the cycle's budget; the search is resumed at the next
    perception if it is the same) as remove_flaw/5.  The answers queue is the planner's own, or one
    that several planners share (option answers/1): a controller of
    many planners then reads them all in one place.

One controller can drive several planners (one per robot), each named
by an Id of the caller's choice:

  - planner_start(+Id, +Domain, +Options) starts one;
  - planner_post(+Id, +Perception) and planner_take_action(+Id, -Action)
    are the asynchronous pair: post the newest state, take whatever the
    planner has left (never blocking; fails when there is nothing new);
    planner_post(+Id, +Seq, +Perception) posts under a sequence number
    of the caller's (a frame's), for a shared answers queue;
  - planner_wait_action(+Id, +Timeout, -Action) waits at most Timeout;
  - planner_step(+Id, +Perception, -Action, +Options) is the lockstep
    call: post the perception and wait for the answer to exactly that
    perception; planner_answers/4 is the same for several planners on a
    shared queue.  With a node budget (max_nodes) instead of a time
    limit the answers do not depend on the machine's speed;
  - planner_current_plan/2, planner_status/2, planner_cycle_times/2,
    planner_stop/1.

A perception is by default the state itself, a list of ground atoms.  A
perception hook (option perception_hook/1) turns any posted term into
the state and the goals the planner is to pursue now (a team's goal
generator choosing per robot), run in the planner's thread; when those
goals change, a plan that no longer pursues them is dropped for a fresh
one (goal replacement).  Every cycle goes through continuouspop_cycle/8:
a perception equal to the previous one on a plan that the previous
cycle left unchanged is answered at once (a fixed point of the repair).

A planner whose cycle throws (or that is made to, planner_kill/1) is
logged with print_message/2 and goes on with a fresh plan (its goals
kept); a perception it was answering gets `noop`, so a lockstep caller
is never left waiting.  The controller keeps running meanwhile.

agent_run/1 is the generic two-thread agent: the calling thread is the
controller, cycling at a fixed period, executing the planner's action or,
when there is none in time, the caller's fallback (the paper's "continue
with a reactive strategy").
*/

:- meta_predicate
    planner_start(+, +, :),
    agent_run(:).

:- dynamic
    planner_record/5,                   % Id, Thread, Mailbox, Answers, OwnAnswers
    planner_stats/2,                    % Id, a stats record
    planner_cycle/2,                    % Id, Milliseconds
    planner_seq/2.                      % Id, LastPostedSeq

%!  planner_start(+Id, +Domain, +Options) is det.
%
%   Start a planner thread for Domain.  Options are those of
%   continuouspop_init/2 (goals/1, goal_source/1, max_nodes/1,
%   time_limit/1, portfolio/1) and
%
%     - depth(+DB): the depth bound (default 12);
%     - perception_hook(:Hook): each posted Perception becomes the
%       state and the goals by `call(Hook, Perception, Given, State,
%       Desired)` in the planner's thread: Given are the goals added at
%       run time that the plan still pursues, State the list of ground
%       atoms believed, Desired the goals to pursue (the goal source,
%       in place of goal_source/1).  A plan whose goals lack one of
%       Desired and hold none of Given starts again from the empty plan.
%       Hook must be a function of Perception and Given (the fixed point
%       of continuouspop_cycle/8 relies on it);
%     - answers(+Queue): answer on Queue, shared with other planners,
%       instead of a queue of the planner's own;
%     - nice(+N): the planner thread's OS nice value (set_thread_nice/1
%       of c/cpop_sched.c), e.g. 10 to keep a controller thread of the
%       same process ahead of its planners on few cores.
%
%   The planner thread is always time-shared (SCHED_OTHER), also when
%   the caller runs real-time (set_thread_realtime/1).
%
%   The planner is set up (continuouspop_init/2) before planner_start/3
%   returns, so a bad option raises here.
%
%   @error permission_error(create, planner, Id) if Id is running.
%   @error existence_error(module, Domain) if Domain is not loaded.

planner_start(Id, Domain, M:Options0) :-
    must_be(ground, Id),
    must_be(atom, Domain),
    must_be(list, Options0),
    (   current_module(Domain)
    ->  true
    ;   existence_error(module, Domain)
    ),
    (   planner_record(Id, _, _, _, _)
    ->  permission_error(create, planner, Id)
    ;   true
    ),
    select_option(depth(DB), Options0, Options1, 12),
    must_be(nonneg, DB),
    select_option(perception_hook(Hook0), Options1, Options2, none),
    select_option(nice(Nice), Options2, Options3, none),
    (   Nice == none
    ->  true
    ;   must_be(between(-20, 19), Nice)
    ),
    (   Hook0 == none
    ->  Hook = none
    ;   Hook = M:Hook0
    ),
    (   select_option(answers(AQ), Options3, Options4)
    ->  Own = false
    ;   message_queue_create(AQ),
        Own = true,
        Options4 = Options3
    ),
    qualify_options(Options4, M, Options5),
    message_queue_create(Mailbox),
    retractall(planner_stats(Id, _)),
    retractall(planner_cycle(Id, _)),
    retractall(planner_seq(Id, _)),
    empty_stats(Stats),
    assertz(planner_stats(Id, Stats)),
    assertz(planner_seq(Id, 0)),
    Config = config(Id, DB, Hook, Nice, Mailbox, AQ),
    thread_self(Me),
    thread_create(planner_main(Domain, Options5, Config, Me), Thread, []),
    thread_get_message(Me, planner_ready(Id, Ready)),
    (   Ready == true
    ->  assertz(planner_record(Id, Thread, Mailbox, AQ, Own))
    ;   thread_join(Thread, _),
        free_planner(Id, Mailbox, AQ, Own),
        throw(Ready)
    ).

free_planner(Id, Mailbox, AQ, Own) :-
    message_queue_destroy(Mailbox),
    (   Own == true
    ->  message_queue_destroy(AQ)
    ;   true
    ),
    retractall(planner_stats(Id, _)),
    retractall(planner_cycle(Id, _)),
    retractall(planner_seq(Id, _)).

qualify_options([], _, []).
qualify_options([O|Os], M, [Q|Qs]) :-
    (   O = goal_source(G)
    ->  Q = goal_source(M:G)
    ;   Q = O
    ),
    qualify_options(Os, M, Qs).

planner(Id, Thread, Mailbox, AQ) :-
    (   planner_record(Id, Thread, Mailbox, AQ, _)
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
%   Perception (a list of ground atoms, the whole current state, or
%   whatever the perception hook reads) becomes the planner's next
%   input, replacing one it has not taken yet.
%
%   @error existence_error(planner, Id) if there is no such planner.

planner_post(Id, Perception) :-
    post_perception(Id, Perception, _).

%!  planner_post(+Id, +Seq, +Perception) is det.
%
%   As planner_post/2, the answer tagged with the caller's sequence
%   number Seq (an integer, e.g. the frame's), for planner_answers/4.
%   Do not mix with planner_post/2 and planner_step/4 on one planner:
%   those number perceptions themselves.
%
%   @error existence_error(planner, Id) if there is no such planner.

planner_post(Id, Seq, Perception) :-
    must_be(integer, Seq),
    planner(Id, _, Mailbox, _),
    replace_perception(Mailbox, perception(Seq, Perception)).

post_perception(Id, Perception, Seq) :-
    planner(Id, _, Mailbox, _),
    with_mutex(cpop_agent,
               (   retract(planner_seq(Id, Seq0)),
                   Seq is Seq0 + 1,
                   assertz(planner_seq(Id, Seq)),
                   replace_perception(Mailbox, perception(Seq, Perception))
               )).

%   A queue of one for perceptions: drop the pending one, then send;
%   goals and requests in the mailbox stay.
replace_perception(Q, Message) :-
    (   take_message(Q, perception(_, _))
    ->  replace_perception(Q, Message)
    ;   thread_send_message(Q, Message)
    ).

%   Take a message matching Pattern if one is queued, never blocking.
%   thread_get_message/3 with timeout(0) goes through a timed wait (some
%   10 µs, and a chance for the scheduler to give the core away, on
%   every frame); a peek does not, so it is tried first.
take_message(Q, Pattern) :-
    thread_peek_message(Q, Pattern),
    thread_get_message(Q, Pattern, [timeout(0)]).

%!  planner_take_action(+Id, -Action) is semidet.
%
%   Action is the planner's newest answer not taken yet (possibly
%   `noop`).  Fails at once if there is none.

planner_take_action(Id, Action) :-
    planner(Id, _, _, AQ),
    newest_action(AQ, Id, 0, Action).

%!  planner_wait_action(+Id, +Timeout, -Action) is semidet.
%
%   As planner_take_action/2, waiting up to Timeout seconds for an
%   answer.

planner_wait_action(Id, Timeout, Action) :-
    must_be_seconds(Timeout),
    planner(Id, _, _, AQ),
    newest_action(AQ, Id, Timeout, Action).

must_be_seconds(S) :-
    must_be(number, S),
    (   S >= 0
    ->  true
    ;   domain_error(non_negative_seconds, S)
    ).

newest_action(AQ, Id, Timeout, Action) :-
    (   take_message(AQ, answer(Id, _, A0, _))
    ->  true
    ;   Timeout > 0,
        thread_get_message(AQ, answer(Id, _, A0, _), [timeout(Timeout)])
    ),
    newer_action(AQ, Id, A0, Action).

newer_action(AQ, Id, A0, Action) :-
    (   take_message(AQ, answer(Id, _, A1, _))
    ->  newer_action(AQ, Id, A1, Action)
    ;   Action = A0
    ).

%!  planner_step(+Id, +Perception, -Action, +Options) is semidet.
%
%   Lockstep: post Perception and wait for the answer to it (answers to
%   earlier perceptions are discarded).  Options: timeout(Seconds)
%   (default none); fails if it passes.

planner_step(Id, Perception, Action, Options) :-
    option(timeout(Timeout), Options, infinite),
    planner(Id, _, _, AQ),
    post_perception(Id, Perception, Seq),
    (   Timeout == infinite
    ->  Deadline = infinite
    ;   get_time(Now),
        Deadline is Now + Timeout
    ),
    answer_to(AQ, Id, Seq, Deadline, Action).

answer_to(AQ, Id, Seq, Deadline, Action) :-
    (   Deadline == infinite
    ->  thread_get_message(AQ, answer(Id, S, A, _))
    ;   get_time(Now),
        Left is max(0, Deadline - Now),
        thread_get_message(AQ, answer(Id, S, A, _), [timeout(Left)])
    ),
    (   S == Seq
    ->  Action = A
    ;   answer_to(AQ, Id, Seq, Deadline, Action)
    ).

%!  planner_answers(+Queue, +Seq, +Ids, -Answers) is det.
%
%   Lockstep for several planners answering on the shared Queue: wait
%   for the answer of every planner in Ids to its perception Seq
%   (posted with planner_post/3).  Answers is a list Id-answer(Action,
%   Outcome), in the order they came.  Answers to older perceptions are
%   dropped.  A planner that gives no answer for a second is given up
%   (it is missing from Answers), so a caller is never stuck.

planner_answers(_, _, [], []) :- !.
planner_answers(Q, Seq, Ids, Answers) :-
    (   thread_get_message(Q, answer(Id, S, A, O), [timeout(1.0)])
    ->  (   S =:= Seq,
            selectchk(Id, Ids, Rest)
        ->  Answers = [Id-answer(A, O)|Answers1],
            planner_answers(Q, Seq, Rest, Answers1)
        ;   planner_answers(Q, Seq, Ids, Answers)
        )
    ;   Answers = []
    ).

%!  planner_take_answers(+Queue, -Answers) is det.
%
%   The asynchronous counterpart of planner_answers/4: Answers is the
%   newest answer of each planner on the shared Queue, Id-answer(Action,
%   Outcome), taken without waiting ([] when there is none).

planner_take_answers(Q, Answers) :-
    take_answers(Q, [], Answers).

take_answers(Q, Acc0, Answers) :-
    (   take_message(Q, answer(Id, _, A, O))
    ->  (   selectchk(Id-_, Acc0, Acc1)
        ->  true
        ;   Acc1 = Acc0
        ),
        take_answers(Q, [Id-answer(A, O)|Acc1], Answers)
    ;   Answers = Acc0
    ).

%!  planner_add_goals(+Id, +Goals) is det.
%
%   Goals join the planner's plan at its next cycle and are kept before
%   the goal source's until they hold.

planner_add_goals(Id, Goals) :-
    must_be(list, Goals),
    planner(Id, _, Mailbox, _),
    thread_send_message(Mailbox, goals(Goals)).

%!  planner_current_plan(+Id, -Plan) is det.
%
%   Plan is the planner's plan after its latest cycle.  The planner is
%   asked for it (between cycles): a plan is not copied out of the
%   thread every cycle, only when someone looks.
%
%   @error existence_error(planner, Id) if there is no such planner.
%   @error timeout_error(current_plan, Id) if the planner does not
%   answer within 10 seconds.

planner_current_plan(Id, Plan) :-
    planner(Id, _, Mailbox, _),
    thread_self(Me),
    thread_send_message(Mailbox, plan(Me)),
    (   thread_get_message(Me, planner_plan(Id, Plan0), [timeout(10)])
    ->  Plan = Plan0
    ;   throw(error(timeout_error(current_plan, Id), _))
    ).

%!  planner_status(+Id, -Status) is det.
%
%   Status is a dict with keys cycles, plans (cycles that found or kept
%   a complete plan), new_plans (cycles whose plan gained a step),
%   actions, noops, replans (cycles whose search found no plan in the
%   budget, remove_flaw/5's `replan`), resets (plans dropped for new
%   goals, goal replacement), restarts, fixed_points (cycles answered
%   at a fixed point, continuouspop_cycle/8), cycle_mean_s and
%   cycle_max_s.

planner_status(Id, Status) :-
    planner(Id, _, _, _),
    planner_stats(Id, Stats),
    findall(Key-V,
            ( member(Key, [cycles, plans, new_plans, actions, noops, replans,
                           resets, restarts, fixed_points, cycle_max_s]),
              stats_data(Key, Stats, V)
            ),
            Pairs),
    stats_cycles(Stats, Cycles),
    stats_cycle_total_s(Stats, Total),
    (   Cycles > 0
    ->  Mean is Total / Cycles
    ;   Mean = 0.0
    ),
    dict_pairs(Status, planner_status, [cycle_mean_s-Mean|Pairs]).

%!  planner_cycle_times(+Id, -Milliseconds) is det.
%
%   Milliseconds are the wall times of the planner's cycles, newest
%   first.

planner_cycle_times(Id, Ms) :-
    planner(Id, _, _, _),
    findall(T, planner_cycle(Id, T), Ms0),
    reverse_list(Ms0, [], Ms).

reverse_list([], Acc, Acc).
reverse_list([X|Xs], Acc, Ys) :-
    reverse_list(Xs, [X|Acc], Ys).

%!  planner_kill(+Id) is det.
%
%   Make the planner's thread raise `killed_by_request` wherever it is
%   (a fault, for tests): it recovers as from any exception.

planner_kill(Id) :-
    planner(Id, Thread, _, _),
    catch(thread_signal(Thread, throw(killed_by_request)), _, true).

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

%!  planner_stop(+Id) is det.
%
%   Stop the planner after its current cycle, wait for its thread and
%   free its queues (a shared answers queue is the caller's to free).

planner_stop(Id) :-
    planner_record(Id, Thread, Mailbox, AQ, Own),
    !,
    thread_send_message(Mailbox, stop),
    thread_join(Thread, _),
    retractall(planner_record(Id, _, _, _, _)),
    free_planner(Id, Mailbox, AQ, Own).
planner_stop(Id) :-
    existence_error(planner, Id).

                 /*******************************
                 *        PLANNER THREAD        *
                 *******************************/

:- thread_local
    in_flight/1,                        % Seq of the perception being answered
    run_time_goal/1,                    % a goal of planner_add_goals/2 not yet met
    desired/1.                          % the perception hook's Desired

planner_main(Domain, Options, Config, Creator) :-
    Config = config(Id, _, _, _, _, _),
    catch(planner_init(Domain, Options, Config), E, true),
    (   var(E)
    ->  empty_plan(Plan0),
        planner_loop(Config, Plan0, Creator)
    ;   thread_send_message(Creator, planner_ready(Id, E))
    ).

planner_init(Domain, Options, Config) :-
    Config = config(_, _, Hook, Nice, _, _),
    % a planner created by a real-time controller thread would inherit
    % its FIFO priority and take the core the controller needs (without
    % the foreign library no thread of this process was made real-time)
    (   \+ sched_library_present
    ->  true
    ;   thread_realtime(0)
    ->  true
    ;   set_thread_realtime(0)
    ),
    (   Nice == none
    ->  true
    ;   set_thread_nice(Nice)
    ),
    (   Hook == none
    ->  Options1 = Options
    ;   select_option(goal_source(_), Options, Options0, none),
        Options1 = [goal_source(desired_goals)|Options0]
    ),
    continuouspop_init(Domain, Options1),
    forall(( option(goals(Goals), Options), member(G, Goals) ),
           assertz(run_time_goal(G))).

%   The goal source when there is a perception hook.
desired_goals(Goals) :-
    desired(Goals),
    Goals \== [].

%   One message at a time; an exception anywhere in handling one (a
%   cycle that throws, or planner_kill/1) is recovered from, so only
%   `stop` ends the thread.  The creator is told the planner is ready
%   from within the first iteration's catch/3: from then on nothing
%   thrown at the thread ends it.
planner_loop(Config, Plan0, Creator) :-
    Config = config(Id, _, _, _, Mailbox, _),
    catch(( (   Creator == none
            ->  true
            ;   thread_send_message(Creator, planner_ready(Id, true))
            ),
            thread_get_message(Mailbox, Message),
            planner_message(Message, Config, Plan0, Next)
          ),
          E,
          recover(E, Config, Plan0, Next)),
    (   Next = continue(Plan)
    ->  planner_loop(Config, Plan, none)
    ;   true
    ).

planner_message(stop, _, _, stop).
planner_message(goals(Goals), _, Plan, continue(Plan)) :-
    add_goals(Goals),
    forall(member(G, Goals), assertz(run_time_goal(G))).
planner_message(plan(From), config(Id, _, _, _, _, _), Plan, continue(Plan)) :-
    thread_send_message(From, planner_plan(Id, Plan)).
planner_message(perception(Seq, Perception), Config, Plan0, continue(Plan)) :-
    Config = config(Id, DB, Hook, _, _, AQ),
    retractall(in_flight(_)),
    assertz(in_flight(Seq)),
    get_time(T0),
    findall(G, run_time_goal(G), Given),
    perceive(Hook, Perception, Given, State, Desired),
    replace_goals(Plan0, Desired, Given, Plan1, Reset),
    continuouspop_cycle(State, ctx(Desired, Given), Plan1, DB, Plan, Action,
                        Outcome, How),
    plan_goals(Plan, Left),
    forall(( run_time_goal(G), \+ memberchk(G, Left) ),
           retract(run_time_goal(G))),
    get_time(T1),
    Elapsed is T1 - T0,
    new_plan(Outcome, Plan0, Plan, Action, New),
    update_stats(Id, cycle(Outcome, New, Reset, Action, How, Elapsed)),
    Ms is Elapsed*1000,
    assertz(planner_cycle(Id, Ms)),
    retract(in_flight(Seq)),
    thread_send_message(AQ, answer(Id, Seq, Action, Outcome)).

perceive(none, State, _, State, []) :-
    !.
perceive(Hook, Perception, Given, State, Desired) :-
    call(Hook, Perception, Given, State, Desired),
    retractall(desired(_)),
    assertz(desired(Desired)).

%   Goal replacement: a plan that no longer pursues the desired goals,
%   and holds no run-time goal, is dropped.
replace_goals(Plan0, Desired, Given, Plan, Reset) :-
    plan_goals(Plan0, Goals),
    (   Goals \== [],
        member(D, Desired),
        \+ memberchk(D, Goals),
        \+ ( member(G, Goals), memberchk(G, Given) )
    ->  empty_plan(Plan),
        Reset = true
    ;   Plan = Plan0,
        Reset = false
    ).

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

%   After an exception: log it, answer the perception in hand with noop,
%   go on with a fresh plan of the same goals.
recover(E, Config, Plan0, continue(Plan)) :-
    Config = config(Id, _, _, _, _, AQ),
    print_message(error, cpop_planner_restarted(Id, E)),
    update_stats(Id, restart),
    (   retract(in_flight(Seq))
    ->  thread_send_message(AQ, answer(Id, Seq, noop, replan))
    ;   true
    ),
    plan_goals(Plan0, Goals),
    add_goals(Goals),
    empty_plan(Plan).

%   A planner's counts (planner_status/2 says what each is) and the
%   total and longest cycle time in seconds.
:- record stats(cycles:integer=0, plans:integer=0, new_plans:integer=0,
                actions:integer=0, noops:integer=0, replans:integer=0,
                resets:integer=0, restarts:integer=0,
                fixed_points:integer=0, cycle_total_s:number=0.0,
                cycle_max_s:number=0.0).

empty_stats(Stats) :-
    default_stats(Stats).

update_stats(Id, Event) :-
    with_mutex(cpop_agent,
               (   retract(planner_stats(Id, S0)),
                   stats_event(Event, S0, S),
                   assertz(planner_stats(Id, S))
               )).

stats_event(restart, S0, S) :-
    count_if(restarts-true, S0, S).
stats_event(cycle(Outcome, New, Reset, Action, How, E), S0, S) :-
    foldl(count_if,
          [ cycles-true,
            plans-(Outcome == planned), replans-(Outcome \== planned),
            new_plans-(New == true), resets-(Reset == true),
            noops-(Action == noop), actions-(Action \== noop),
            fixed_points-(How == fixed_point)
          ],
          S0, S1),
    stats_cycle_total_s(S1, T),
    stats_cycle_max_s(S1, M),
    T1 is T + E,
    M1 is max(M, E),
    set_stats_fields([cycle_total_s(T1), cycle_max_s(M1)], S1, S).

count_if(Field-Condition, S0, S) :-
    (   call(Condition)
    ->  stats_data(Field, S0, V0),
        V is V0 + 1,
        Set =.. [Field, V],
        set_stats_field(Set, S0, S)
    ;   S = S0
    ).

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

prolog:message(killed_by_request) -->
    [ 'made to fail on request (planner_kill/1)' ].
