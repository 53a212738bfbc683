/*  plunit tests for pl/continuouspop.pl: the paper's repair steps, and
    Russell & Norvig's continuous-planning example (AIMA 2nd ed., 12.6)
    replayed cycle by cycle with assertions on the plan term.
*/

:- ensure_loaded(cpop_path).

:- use_module(cpop(continuouspop)).
:- use_module(cpop(pop),
              [plan_steps/2, pop_search/5, pop_search_start/5, pop_search_resume/4, initial_plan/2]).
:- use_module(cpop(domains/blocks), []).
:- use_module(library(plunit)).
:- use_module(library(lists), [member/2, append/3]).

% a chain: first supplies p, second needs p and supplies g
cp_chain:preconditions(first, []).
cp_chain:preconditions(second, [p]).
cp_chain:achieves(first, p).
cp_chain:achieves(second, g).
cp_chain:deletes(second, none).

% the blocks world, each move proving a test, tick/3 (once for each
% ground move, pop.pl memoises it), which throws once its fuse (a
% global variable, a count of proofs) has burnt down
cp_flaky:preconditions(A, Ps) :-
    blocks:preconditions(A, Ps0),
    A = move(B, From, To),
    append(Ps0, [tick(B, From, To)], Ps).
cp_flaky:achieves(A, E) :-
    blocks:achieves(A, E).
cp_flaky:deletes(A, E) :-
    blocks:deletes(A, E).
cp_flaky:tick(_, _, _) :-
    (   nb_current(cp_flaky_fuse, N),
        integer(N)
    ->  (   N =< 0
        ->  nb_setval(cp_flaky_fuse, off),
            throw(cp_flaky_fuse)
        ;   N1 is N - 1,
            nb_setval(cp_flaky_fuse, N1)
        )
    ;   true
    ).

table_state([on(a, table), on(b, table), on(c, table), on(d, table),
             clear(a), clear(b), clear(c), clear(d)]).

steps(plan(As, _, _, _, _), Actions) :-
    findall(A, member(act(_, A), As), Actions0),
    msort(Actions0, Actions).

%   Goal sources for the tests.
:- dynamic served/1.

one_batch(Goals) :-
    \+ served(_),
    assertz(served(once)),
    Goals = [on(a, b)].

broken_source(_) :-
    throw(error(type_error(list, nonsense), _)).

%   The broken source's error is logged as a warning: record it, print
%   nothing.
:- dynamic logged/1.
:- multifile user:message_hook/3.
user:message_hook(error(type_error(list, nonsense), _), warning, _) :-
    assertz(user:logged(broken_source)).

:- begin_tests(continuouspop).

test(russell_norvig_scenario) :-
    continuouspop_init(blocks, [goals([on(c, d), on(d, b)])]),
    table_state(S0),
    update_effects(S0),
    empty_plan(P0),
    % cycle 0, by hand: the goals are added and planned
    add_new_goals(P0, P1),
    assertion(P1 == plan([], [], [], [goal(on(c, d), finish), goal(on(d, b), finish)], [])),
    solve_open_preconditions(P1, 6, P2),
    assertion(steps(P2, [move(c, table, d), move(d, table, b)])),
    P2 = plan(As2, Os2, Ls2, [], _),
    memberchk(act(Nc, move(c, table, d)), As2),
    memberchk(act(Nd, move(d, table, b)), As2),
    assertion(memberchk(Nd < Nc, Os2)),   % d before c: c on d would take clear(d)
    assertion(memberchk(cl(Nd, on(d, b), finish), Ls2)),
    % another agent puts d on b before we act
    update_effects([on(a, table), on(b, table), on(c, table), on(d, b),
                    clear(a), clear(c), clear(d)]),
    remove_unsupported_links(P2, P3),
    P3 = plan(_, _, Ls3, Agenda3, _),
    assertion(\+ memberchk(cl(start, on(d, table), Nd), Ls3)),
    assertion(\+ memberchk(cl(start, clear(b), Nd), Ls3)),
    assertion(memberchk(goal(on(d, table), Nd), Agenda3)),
    remove_redundant_actions(P3, P4),
    P4 = plan(As4, _, Ls4, Agenda4, _),
    assertion(memberchk(cl(start, on(d, b), finish), Ls4)),
    assertion(As4 = [act(Nc, move(c, table, d))]),
    assertion(\+ member(goal(_, Nd), Agenda4)),
    % the rest of the cycle executes move(c, table, d)
    remove_flaw(P2, 6, P5, A5),
    assertion(A5 == move(c, table, d)),
    assertion(P5 = plan([], [], _, [], [])),
    P5 = plan(_, _, Ls5, _, _),
    assertion(memberchk(cl(start, on(c, d), finish), Ls5)),
    assertion(memberchk(cl(start, on(d, b), finish), Ls5)),
    % the move fails: c lands on a; on(c, d) is open again and re-planned
    S6 = [on(a, table), on(b, table), on(c, a), on(d, b), clear(c), clear(d)],
    update_effects(S6),
    remove_unsupported_links(P5, P6),
    assertion(P6 = plan([], [], [cl(start, on(d, b), finish)], [goal(on(c, d), finish)], [])),
    remove_flaw(P5, 6, P7, A7),
    assertion(A7 == move(c, a, d)),
    % it works this time: the goals hold, they are history
    update_effects([on(a, table), on(b, table), on(c, d), on(d, b), clear(c), clear(a)]),
    remove_flaw(P7, 6, P8, A8),
    assertion(A8 == noop),
    assertion(P8 == plan([], [], [], [], [])),
    % a new goal given afterwards is picked up
    add_goals([on(a, c)]),
    remove_flaw(P8, 6, P9, A9),
    assertion(A9 == move(a, table, c)),
    assertion(P9 = plan([], [], [cl(start, on(a, c), finish)], [], [])).

test(redundant_actions_cascade) :-
    continuouspop_init(cp_chain, [goals([g])]),
    update_effects([]),
    empty_plan(P0),
    add_new_goals(P0, P1),
    solve_open_preconditions(P1, 4, P2),
    assertion(steps(P2, [first, second])),
    % g now holds: second supplies nothing, then first supplies nothing
    update_effects([g]),
    remove_redundant_actions(P2, P3),
    assertion(P3 == plan([], [], [cl(start, g, finish)], [], [])).

test(unexecuted_action_needs_start_support) :-
    continuouspop_init(cp_chain, [goals([g])]),
    update_effects([]),
    empty_plan(P0),
    add_new_goals(P0, P1),
    solve_open_preconditions(P1, 4, P2),
    unexecuted_action(P2, P3, A),
    % second waits for first; first is executable
    assertion(A == first),
    P3 = plan(As3, Os3, Ls3, [], _),
    assertion(As3 = [act(_, second)]),
    assertion(Os3 == []),
    assertion(memberchk(cl(start, p, _), Ls3)).

test(failed_repair_gives_noop_and_fresh_plan) :-
    continuouspop_init(blocks, [goals([on(a, b), on(b, a)])]),
    update_effects([on(a, table), on(b, table), clear(a), clear(b)]),
    empty_plan(P0),
    remove_flaw(P0, 4, P1, A1, Outcome),
    assertion(A1 == noop),
    assertion(Outcome == replan),
    assertion(P1 == plan([], [], [], [goal(on(a, b), finish), goal(on(b, a), finish)], [])),
    % and it keeps answering
    remove_flaw(P1, 4, _, A2),
    assertion(A2 == noop).

%   Two cycles on unreachable goals: the second repair gives back the
%   plan it was given, so a third on the same beliefs is a fixed point.
impossible_twice(S, Options, P2) :-
    S = [on(a, table), on(b, table), clear(a), clear(b)],
    continuouspop_init(blocks, [goals([on(a, b), on(b, a)]), max_nodes(200)|Options]),
    empty_plan(P0),
    continuouspop_cycle(S, ctx, P0, 4, P1, A1, O1, H1),
    assertion(H1-A1-O1 == repaired-noop-replan),
    continuouspop_cycle(S, ctx, P1, 4, P2, A2, O2, H2),
    assertion(H2-A2-O2 == repaired-noop-replan),
    assertion(P2 == P1).

test(fixed_point_answers_as_the_full_cycle) :-
    impossible_twice(S, [], P2),
    continuouspop_cycle(S, ctx, P2, 4, P3, A3, O3, H3),
    assertion(H3 == fixed_point),
    % the full repair from the same plan and beliefs, run again
    continuouspop_init(blocks, [max_nodes(200)]),
    update_effects(S),
    remove_flaw(P2, 4, Pf, Af, Of),
    assertion(P3 == Pf),
    assertion(A3-O3 == Af-Of),
    assertion(P3 == plan([], [], [], [goal(on(a, b), finish), goal(on(b, a), finish)], [])).

test(no_fixed_point_when_anything_differs) :-
    impossible_twice(S, [], P2),
    % another context (say another goal from a goal generator)
    continuouspop_cycle(S, other, P2, 4, _, _, _, H1),
    assertion(H1 == repaired),
    % other beliefs
    impossible_twice(S, [], P3),
    S1 = [on(a, table), on(b, table), clear(a), clear(b), on(c, table), clear(c)],
    continuouspop_cycle(S1, ctx, P3, 4, _, _, _, H2),
    assertion(H2 == repaired),
    % a goal given since: it joins the plan
    impossible_twice(S, [], P4),
    add_goals([on(c, a)]),
    continuouspop_cycle(S, ctx, P4, 4, P5, _, _, H3),
    assertion(H3 == repaired),
    plan_goals(P5, Goals),
    assertion(memberchk(on(c, a), Goals)),
    % a time limit: the search depends on the machine, no short cut
    impossible_twice(S, [time_limit(5)], P6),
    continuouspop_cycle(S, ctx, P6, 4, _, _, _, H4),
    assertion(H4 == repaired).

test(a_cycle_that_acts_is_no_fixed_point) :-
    S = [on(a, table), on(b, table), clear(a), clear(b)],
    continuouspop_init(blocks, [goals([on(a, b)])]),
    empty_plan(P0),
    continuouspop_cycle(S, ctx, P0, 4, P1, A1, planned, repaired),
    assertion(A1 == move(a, table, b)),
    % the move has not happened yet: the same beliefs, the plan repaired again
    continuouspop_cycle(S, ctx, P1, 4, _, A2, planned, H2),
    assertion(H2 == repaired),
    assertion(A2 == move(a, table, b)).

test(replan_from_current_state) :-
    continuouspop_init(blocks, [goals([on(a, b)]), max_nodes(1)]),
    update_effects([on(a, table), on(b, table), clear(a), clear(b)]),
    empty_plan(P0),
    % a budget of one node cannot finish the plan: noop, fresh plan
    remove_flaw(P0, 4, P1, noop, replan),
    % the world changes; with a budget the fresh plan is made from it
    continuouspop_init(blocks, [max_nodes(100)]),
    update_effects([on(a, c), on(c, table), on(b, table), clear(a), clear(b)]),
    remove_flaw(P1, 4, _, A),
    assertion(A == move(a, c, b)).

test(goal_source_used_when_no_goals) :-
    retractall(user:served(_)),
    continuouspop_init(blocks, [goal_source(one_batch)]),
    update_effects([on(a, table), on(b, table), clear(a), clear(b)]),
    empty_plan(P0),
    remove_flaw(P0, 4, P1, A1),
    assertion(A1 == move(a, table, b)),
    update_effects([on(a, b), on(b, table), clear(a)]),
    remove_flaw(P1, 4, P2, A2),
    assertion(A2 == noop),
    % the source is empty now: the planner keeps answering noop
    remove_flaw(P2, 4, P3, A3),
    assertion(A3 == noop),
    assertion(P3 == plan([], [], [], [], [])).

test(goal_source_error_is_no_goals) :-
    continuouspop_init(blocks, [goal_source(broken_source)]),
    update_effects([on(a, table), clear(a)]),
    empty_plan(P0),
    retractall(user:logged(_)),
    catch(remove_flaw(P0, 4, P1, A), E, true),
    assertion(var(E)),
    assertion(user:logged(broken_source)),
    assertion(A == noop),
    assertion(P1 == plan([], [], [], [], [])).

test(beliefs_are_per_thread) :-
    update_effects([on(a, table)]),
    thread_create(( update_effects([on(b, table)]),
                    findall(P, holds(P, init), Ps),
                    Ps == [on(b, table)]
                  ), T, []),
    thread_join(T, Status),
    assertion(Status == true),
    findall(P, holds(P, init), Mine),
    assertion(Mine == [on(a, table)]).

test(bad_perception, error(type_error(list, oops))) :-
    update_effects(oops).

test(non_ground_perception, error(instantiation_error, _)) :-
    update_effects([on(_, table)]).

test(continuouspop_loop) :-
    nb_setval(cp_test_inputs,
              [ [on(a, table), on(b, table), clear(a), clear(b)],
                [on(a, b), on(b, table), clear(a)]
              ]),
    nb_setval(cp_test_actions, []),
    continuouspop_init(blocks, [goals([on(a, b)]),
                                perceive(cp_next_input), execute(cp_record_action)]),
    empty_plan(P0),
    continuouspop(P0, 4),
    nb_getval(cp_test_actions, Actions),
    assertion(Actions == [noop, move(a, table, b)]).

:- end_tests(continuouspop).

cp_next_input(P) :-
    nb_getval(cp_test_inputs, [P|Ps]),
    nb_setval(cp_test_inputs, Ps).

cp_record_action(A, _Plan, _Outcome) :-
    nb_getval(cp_test_actions, As),
    nb_setval(cp_test_actions, [A|As]).

                 /*******************************
                 *   THE SEARCH ACROSS CYCLES   *
                 *******************************/

%   Five blocks in two towers and one on the table, to be stacked into
%   one tower: a search of some fifty expansions.
five_blocks([on(a, b), on(b, table), on(c, d), on(d, table), on(e, table),
             clear(a), clear(c), clear(e)],
            [on(d, c), on(c, b), on(b, e), on(e, a)]).

%   The search Search0 resumed with Budget until it ends: Result and the
%   number of pieces it took.
in_pieces(Search0, Budget, Result, Pieces) :-
    in_pieces(Search0, Budget, Result, 1, Pieces).

in_pieces(Search0, Budget, Result, N, Pieces) :-
    pop_search_resume(Search0, Budget, Result0, Search),
    (   Result0 = paused(_, _)
    ->  N1 is N + 1,
        in_pieces(Search, Budget, Result, N1, Pieces)
    ;   Result = Result0,
        Pieces = N
    ).

%   Cycles of remove_flaw/5 on unchanging beliefs until one plans: the
%   action and the number of cycles (at most Max).
cycles_until_planned(Plan0, DB, Max, Action, Cycles) :-
    cycles_until_planned(Plan0, DB, Max, Action, 1, Cycles).

cycles_until_planned(Plan0, DB, Max, Action, N, Cycles) :-
    N =< Max,
    remove_flaw(Plan0, DB, Plan, Action0, Outcome),
    (   Outcome == planned
    ->  Action = Action0,
        Cycles = N
    ;   assertion(Action0 == noop),
        N1 is N + 1,
        cycles_until_planned(Plan, DB, Max, Action, N1, Cycles)
    ).

:- begin_tests(continuouspop_search).

test(resumed_search_expands_as_one_search) :-
    five_blocks(S, G),
    initial_plan(G, P0),
    forall(member(Options, [ [depth(12)],
                             [depth(12), portfolio([[heuristic(addr), flaw_order(zlifo)], []]),
                              slice(50)]
                           ]),
           (   pop_search(blocks, S, P0, plan(Plan, stats(E, Gen, _)), Options),
               forall(member(Budget, [budget(1, inf), budget(7, inf), budget(inf, 0.002)]),
                      (   pop_search_start(blocks, S, P0, Options, Search),
                          in_pieces(Search, Budget, Result, Pieces),
                          assertion(Result = plan(_, stats(E, Gen, _))),
                          Result = plan(PlanR, _),
                          assertion(PlanR =@= Plan),
                          (   Budget = budget(N, inf)
                          ->  assertion(Pieces =:= ceiling(E / N))
                          ;   true
                          )
                      ))
           )).

%   The five blocks in Domain: the expansions of one uninterrupted
%   search and its plan's first step, and the planner set up for them
%   with ten expansions a cycle.
five_blocks_planner(Domain, E, First) :-
    five_blocks(S, G),
    initial_plan(G, P0),
    msort(S, Sorted),
    pop_search(Domain, Sorted, P0, plan(Plan, stats(E, _, _)), [depth(12)]),
    plan_steps(Plan, [First|_]),
    continuouspop_init(Domain, [goals(G), max_nodes(10)]),
    update_effects(S).

test(cycles_resume_the_search) :-
    five_blocks_planner(blocks, E, First),
    empty_plan(Empty),
    cycles_until_planned(Empty, 12, 100, Action, Cycles),
    assertion(Cycles =:= ceiling(E / 10)),
    assertion(Action == First).

test(a_new_state_is_a_new_search) :-
    five_blocks(S, G),
    continuouspop_init(blocks, [goals(G), max_nodes(10)]),
    update_effects(S),
    empty_plan(P0),
    remove_flaw(P0, 12, P1, noop, replan),
    % e is put on a: the goals are the same, the search starts again
    update_effects([on(a, b), on(b, table), on(c, d), on(d, table), on(e, a),
                    clear(c), clear(e)]),
    initial_plan(G, Fresh),
    pop_search(blocks, [on(a, b), on(b, table), on(c, d), on(d, table), on(e, a),
                        clear(c), clear(e)],
               Fresh, plan(_, stats(E, _, _)), [depth(12)]),
    cycles_until_planned(P1, 12, 100, _, Cycles),
    assertion(Cycles =:= ceiling(E / 10)).

%   The first cycle towards a on b on c from the table: b is moved onto
%   c, and the plan left is move(a, table, b).
tower_started(P1) :-
    continuouspop_init(blocks, [goals([on(a, b), on(b, c)])]),
    update_effects([on(a, table), on(b, table), on(c, table), on(d, table),
                    clear(a), clear(b), clear(c), clear(d)]),
    empty_plan(P0),
    remove_flaw(P0, 2, P1, move(b, table, c), planned),
    assertion(steps(P1, [move(a, table, b)])).

test(failed_repair_falls_back_to_a_fresh_plan) :-
    tower_started(P1),
    % a was put on d meanwhile: move(a, table, b) has no repair of one
    % step (a must come off d first), a fresh plan has, move(a, d, b)
    update_effects([on(a, d), on(b, c), on(c, table), on(d, table), clear(a), clear(b)]),
    remove_flaw(P1, 1, _, Action, Outcome),
    assertion(Action-Outcome == move(a, d, b)-planned).

test(a_plan_kept_while_the_search_runs) :-
    tower_started(P1),
    % d was put on b: with one node the repair cannot finish; the plan
    % that still holds is kept, not dropped for a fresh one
    continuouspop_init(blocks, [max_nodes(1)]),
    update_effects([on(a, table), on(b, c), on(c, table), on(d, b), clear(a), clear(d)]),
    remove_flaw(P1, 4, P2, noop, replan),
    assertion(steps(P2, [move(a, table, b)])),
    plan_goals(P2, Goals),
    assertion(msort(Goals, [on(a, b), on(b, c)])).

%   Steps 1-3 of remove_flaw/5 on Plan0 and the beliefs: the plan
%   solve_open_preconditions/4 is given.
repaired_steps(Plan0, Plan) :-
    add_new_goals(Plan0, Plan1),
    remove_unsupported_links(Plan1, Plan2),
    remove_redundant_actions(Plan2, Plan).

%   The expansions of an uninterrupted search for a completion of Plan.
expansions(State, Plan, DB, Kind, E) :-
    msort(State, Sorted),
    pop_search(blocks, Sorted, Plan, Result, [depth(DB)]),
    Result =.. [Kind, _, stats(E, _, _)].

test(an_exhausted_repair_is_not_searched_again) :-
    tower_started(P1),
    % a was put on d: move(a, table, b) has no repair of one step, and
    % the repair's space is exhausted in the first cycle; from then on
    % the fresh plan's search has the cycle's whole budget, two nodes
    State = [on(a, d), on(b, c), on(c, table), on(d, table), clear(a), clear(b)],
    continuouspop_init(blocks, [max_nodes(2)]),
    update_effects(State),
    repaired_steps(P1, P2),
    expansions(State, P2, 1, no_plan, Repair),
    assertion(Repair =:= 1),
    plan_goals(P2, Goals),
    initial_plan(Goals, Fresh),
    expansions(State, Fresh, 1, plan, Fallback),
    cycles_until_planned(P1, 1, 20, Action, Cycles),
    assertion(Action == move(a, d, b)),
    assertion(Cycles =:= 1 + ceiling((Fallback - 1) / 2)).

test(a_search_left_by_an_exception_starts_again,
     [ cleanup(nb_setval(cp_flaky_fuse, off))
     ]) :-
    nb_setval(cp_flaky_fuse, off),
    five_blocks_planner(cp_flaky, E, First),
    empty_plan(Empty),
    remove_flaw(Empty, 12, P1, noop, replan),
    % the second cycle throws in the middle of its piece, after some of
    % its plans have joined the set of plans seen; the search is not
    % resumed from the state the first cycle left, it starts again
    nb_setval(cp_flaky_fuse, 5),
    catch(remove_flaw(P1, 12, _, _, _), cp_flaky_fuse, true),
    assertion(nb_getval(cp_flaky_fuse, off)),
    cycles_until_planned(P1, 12, 100, Action, Cycles),
    assertion(Action == First),
    assertion(Cycles =:= ceiling(E / 10)).

test(a_cycle_without_a_plan_keeps_the_plan) :-
    tower_started(P1),
    State = [on(a, table), on(b, c), on(c, table), on(d, b), clear(a), clear(d)],
    continuouspop_init(blocks, [max_nodes(1)]),
    update_effects(State),
    repaired_steps(P1, P2),
    solve_open_preconditions(P2, 4, P3, Outcome),
    assertion(Outcome == replan),
    assertion(P3 == P2),
    % solve_open_preconditions/3 is the same step, failing for replan
    assertion(\+ solve_open_preconditions(P2, 4, _)).

:- end_tests(continuouspop_search).
