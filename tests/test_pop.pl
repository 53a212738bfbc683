/*  plunit tests for pl/pop.pl: plans, threats, static and derived
    conditions, limits, search strategies and errors.
*/

:- ensure_loaded(cpop_path).

:- use_module(cpop(pop)).
:- use_module(cpop(domains/blocks), []).
:- use_module(cpop(domains/grid), []).
:- use_module(cpop(pddl), [pddl_load/5]).
:- use_module(library(plunit)).
:- use_module(support/raises, [raises/2]).
:- use_module(library(lists), [nth1/3, subtract/3, member/2]).
:- use_module(library(apply), [foldl/4, maplist/2]).

%   Small domains for single behaviours, as module-qualified clauses.

% promotion: kill_r deletes the r that use_r takes from Start
pop_promote:preconditions(use_r, [r]).
pop_promote:preconditions(kill_r, []).
pop_promote:achieves(use_r, g1).
pop_promote:achieves(kill_r, g2).
pop_promote:deletes(kill_r, r).

% demotion: make_h deletes the g that make_g supplies to finish
pop_demote:preconditions(make_g, []).
pop_demote:preconditions(make_h, []).
pop_demote:achieves(make_g, g).
pop_demote:achieves(make_h, h).
pop_demote:deletes(make_h, g).

% separation: wipe(X) may delete at(a), which Start supplies to finish
pop_separate:preconditions(wipe(_), []).
pop_separate:achieves(wipe(_), h).
pop_separate:deletes(wipe(X), at(X)).

% derived relation: ready <- has(a), has(b)
pop_derived:preconditions(get(X), [item(X)]).
pop_derived:achieves(get(X), has(X)).
pop_derived:deletes(get(_), none).
pop_derived:(ready <- has(a), has(b)).
pop_derived:(item(X) << member(X, [a, b])).

% tests: count(N) up to 3 by inc(N, N1), N1 bound by succ/2
pop_count:preconditions(inc(N, N1), [count(N), N < 3, succ(N, N1)]).
pop_count:achieves(inc(_, N1), count(N1)).
pop_count:deletes(inc(N, _), count(N)).

% PDDL-like statics: types and a never-changing in_city/2 as << facts
pop_trucks:preconditions(drive(T, From, To, City),
                         [truck(T), at(T, From), in_city(From, City),
                          in_city(To, City), From \= To]).
pop_trucks:achieves(drive(T, _, To, _), at(T, To)).
pop_trucks:deletes(drive(T, From, _, _), at(T, From)).
pop_trucks:(truck(t1) << true).
pop_trucks:(truck(t2) << true).
pop_trucks:(in_city(L, C) << located(L, C)).
pop_trucks:located(l1, c1).
pop_trucks:located(l2, c1).
pop_trucks:located(l3, c1).
pop_trucks:located(m1, c2).
pop_trucks:located(m2, c2).

% unsafe open conditions: kill may come before use and deletes u, which
% three steps make; s has one maker
pop_unsafe:preconditions(use, [u, s]).
pop_unsafe:preconditions(kill, []).
pop_unsafe:preconditions(make_u(_), []).
pop_unsafe:preconditions(make_s, []).
pop_unsafe:achieves(use, g).
pop_unsafe:achieves(kill, k).
pop_unsafe:achieves(make_u(I), u) :-
    member(I, [1, 2, 3]).
pop_unsafe:achieves(make_s, s).
pop_unsafe:deletes(kill, u).

% local open conditions: x (three makers) of a newer step than y (one)
pop_local:preconditions(need_x, [x]).
pop_local:preconditions(need_y, [y]).
pop_local:preconditions(make_x(_), []).
pop_local:preconditions(make_y, []).
pop_local:achieves(need_x, gx).
pop_local:achieves(need_y, gy).
pop_local:achieves(make_x(I), x) :-
    member(I, [1, 2, 3]).
pop_local:achieves(make_y, y).

% two threats: kill_m threatens the link make_m -> use (demotion or
% promotion), kill_r the link start -> use (promotion only)
pop_threats:preconditions(use, [r, m]).
pop_threats:preconditions(make_m, []).
pop_threats:preconditions(kill_m, []).
pop_threats:preconditions(kill_r, []).
pop_threats:achieves(use, g).
pop_threats:achieves(make_m, m).
pop_threats:achieves(kill_m, k2).
pop_threats:achieves(kill_r, k1).
pop_threats:deletes(kill_m, m).
pop_threats:deletes(kill_r, r).

% a robot that must be in room b for two drops; moves from a room to
% itself change nothing
pop_rooms:preconditions(move(X, Y), [room(X), room(Y), at(X)]).
pop_rooms:preconditions(drop(I), [at(b), held(I)]).
pop_rooms:achieves(move(_, Y), at(Y)).
pop_rooms:achieves(move(_, Y), visited(Y)).
pop_rooms:achieves(drop(I), done(I)).
pop_rooms:deletes(move(X, _), at(X)).
pop_rooms:deletes(drop(I), held(I)).
pop_rooms:(room(a) << true).
pop_rooms:(room(b) << true).

% the same with action costs: a move costs 5, a drop 1 (no answer)
pop_costly:preconditions(move(X, Y), [room(X), room(Y), at(X)]).
pop_costly:preconditions(drop(I), [at(b), held(I)]).
pop_costly:achieves(move(_, Y), at(Y)).
pop_costly:achieves(drop(I), done(I)).
pop_costly:deletes(move(X, _), at(X)).
pop_costly:deletes(drop(I), held(I)).
pop_costly:(room(a) << true).
pop_costly:(room(b) << true).
pop_costly:action_cost(move(_, _), 5).

% an action with no preconditions/2 clause
pop_broken:preconditions(other, []).
pop_broken:achieves(orphan, g).

sussman_state([on(c, a), on(a, table), on(b, table), clear(c), clear(b)]).

%!  executes(+Domain, +State0, +Steps, -State) is semidet.
%
%   Steps run in order from State0: each step's preconditions hold
%   (fluents in the state, the rest proved) when it runs.
executes(_, State, [], State).
executes(D, S0, [A|As], S) :-
    D:preconditions(A, Ps),
    maplist(holds_in(D, S0), Ps),
    !,
    findall(E, D:deletes(A, E), Dels),
    findall(E, D:achieves(A, E), Adds),
    subtract(S0, Dels, S1),
    subtract(Adds, S1, New),
    append(S1, New, S2),
    executes(D, S2, As, S).

holds_in(D, S, C) :-
    (   C = (X \= Y)
    ->  X \= Y
    ;   condition_kind(D, C, fluent)
    ->  memberchk(C, S)
    ;   condition_kind(D, C, static)
    ->  D:(C << Body),
        call(D:Body)
    ;   call(D:C)
    ).

solves(D, State, Goals, Plan) :-
    plan_steps(Plan, Steps),
    executes(D, State, Steps, Final),
    forall(member(G, Goals), memberchk(G, Final)).

%   The search's trace (debug topic cpop(search)), caught here: the
%   number of each plan expanded.
:- multifile prolog:debug_print_hook/3.
:- dynamic traced_expansion/1.

prolog:debug_print_hook(cpop(search), 'expanded ~d: ~p, ~d children', _:[N|_]) :-
    assertz(traced_expansion(N)).

:- begin_tests(pop).

test(sussman_anomaly, Len == 3) :-
    sussman_state(S),
    Goals = [on(a, b), on(b, c)],
    plan(blocks, S, Goals, Plan),
    assertion(solves(blocks, S, Goals, Plan)),
    plan_steps(Plan, Steps),
    length(Steps, Len),
    Plan = plan(_, _, _, Agenda, _),
    assertion(Agenda == []).

test(plan_term_shape) :-
    sussman_state(S),
    plan(blocks, S, [on(a, b), on(b, c)], plan(As, Os, Ls, Agenda, _DC)),
    assertion(Agenda == []),
    forall(member(A, As), assertion(A = act(_, move(_, _, _)))),
    assertion(memberchk(cl(_, on(a, b), finish), Ls)),
    assertion(memberchk(cl(_, on(b, c), finish), Ls)),
    assertion(memberchk(cl(start, on(c, a), _), Ls)),
    % the orderings are transitively closed
    forall(( member(X < Y, Os), member(Y < Z, Os) ),
           assertion(memberchk(X < Z, Os))).

test(linearisation_respects_orderings) :-
    sussman_state(S),
    plan(blocks, S, [on(a, b), on(b, c)], Plan),
    plan_actions(Plan, Steps),
    Plan = plan(_, Os, _, _, _),
    forall(member(X < Y, Os),
           ( nth1(IX, Steps, act(X, _)),
             nth1(IY, Steps, act(Y, _)),
             assertion(IX < IY)
           )).

test(four_block_reversal_is_optimal, Len == 4) :-
    S = [on(a, table), on(b, a), on(c, b), on(d, c), clear(d)],
    Goals = [on(a, b), on(b, c), on(c, d)],
    plan(blocks, S, Goals, Plan),
    assertion(solves(blocks, S, Goals, Plan)),
    plan_steps(Plan, Steps),
    length(Steps, Len).

test(goal_already_true, Plan == plan([], [], [cl(start, on(a, b), finish)], [], [])) :-
    plan(blocks, [on(a, b), on(b, table), clear(a)], [on(a, b)], Plan).

test(table_always_clear) :-
    % no clear(table) in the state: moving onto the table needs none
    plan(blocks, [on(a, b), on(b, table), clear(a)], [on(b, a)], Plan),
    plan_steps(Plan, Steps),
    assertion(Steps == [move(a, b, table), move(b, table, a)]).

test(no_detour_two_cells, Len == 2) :-
    plan(grid, [at(c(2, 2))], [at(c(4, 2))], Plan),
    assertion(solves(grid, [at(c(2, 2))], [at(c(4, 2))], Plan)),
    plan_steps(Plan, Steps),
    length(Steps, Len).

test(no_detour_ten_cells, Len == 10) :-
    plan(grid, [at(c(2, 2))], [at(c(12, 7))], Plan),
    assertion(solves(grid, [at(c(2, 2))], [at(c(12, 7))], Plan)),
    plan_steps(Plan, Steps),
    length(Steps, Len).

test(grab_four_moves_fit_the_bound, Len == 5) :-
    % the original failed on 5-step trips inside DB = 6
    plan(grid, [at(c(1, 1))], [at(c(6, 1))], Plan, [depth(6)]),
    plan_steps(Plan, Steps),
    length(Steps, Len).

test(promotion) :-
    plan(pop_promote, [r], [g1, g2], plan(As, Os, _, [], _)),
    memberchk(act(U, use_r), As),
    memberchk(act(K, kill_r), As),
    assertion(memberchk(U < K, Os)).

test(demotion) :-
    plan(pop_demote, [], [g, h], plan(As, Os, _, [], _)),
    memberchk(act(G, make_g), As),
    memberchk(act(H, make_h), As),
    assertion(memberchk(H < G, Os)).

test(separation) :-
    plan(pop_separate, [at(a)], [at(a), h], plan(As, Os, Ls, [], DC)),
    assertion(As = [act(_, wipe(X))]),
    As = [act(_, wipe(X))],
    assertion(var(X)),
    assertion(Os == []),
    assertion(memberchk(cl(start, at(a), finish), Ls)),
    assertion(DC = [at(X1) \= at(a)]),
    DC = [at(X1) \= _],
    assertion(X1 == X).

test(derived_goal_expands, Steps == [get(a), get(b)]) :-
    plan(pop_derived, [], [ready], Plan),
    plan_steps(Plan, Steps0),
    msort(Steps0, Steps).

test(static_and_test_preconditions, Steps == [inc(0, 1), inc(1, 2)]) :-
    plan(pop_count, [count(0)], [count(2)], Plan),
    plan_steps(Plan, Steps).

test(test_bounds_plan, fail) :-
    plan(pop_count, [count(0)], [count(4)], _, [depth(6)]).

test(complete_plan) :-
    sussman_state(S),
    plan(blocks, S, [on(a, b), on(b, c)], Plan),
    assertion(complete_plan(blocks, Plan)),
    initial_plan([on(a, b)], Open),
    assertion(\+ complete_plan(blocks, Open)),
    % a step that may delete a linked fluent before its consumer: a threat
    Threatened = plan([act(1, move(b, table, a))], [], [cl(start, clear(a), finish)], [], []),
    assertion(\+ complete_plan(blocks, Threatened)).

test(statics_bind_parameters, Steps == [drive(t1, l1, l3, c1), drive(t2, m1, m2, c2)]) :-
    plan(pop_trucks, [at(t1, l1), at(t2, m1)], [at(t1, l3), at(t2, m2)], Plan),
    plan_steps(Plan, Steps0),
    msort(Steps0, Steps).

test(statics_exclude_other_city, fail) :-
    plan(pop_trucks, [at(t2, m1)], [at(t2, l1)], _).

test(condition_kinds) :-
    assertion(condition_kind(grid, at(c(1, 1)), fluent)),
    assertion(condition_kind(grid, valid_move(_, _), static)),
    assertion(condition_kind(blocks, _ \= _, inequality)),
    assertion(condition_kind(pop_derived, ready, derived)),
    assertion(condition_kind(pop_count, _ < _, test)).

test(unsatisfiable_within_depth, fail) :-
    sussman_state(S),
    plan(blocks, S, [on(a, b), on(b, c)], _, [depth(2)]).

test(depth_zero_needs_no_steps) :-
    plan(blocks, [on(a, b), on(b, table), clear(a)], [on(a, b)], _, [depth(0)]).

test(node_budget, Why == max_nodes) :-
    sussman_state(S),
    initial_plan([on(a, b), on(b, c)], P0),
    pop_search(blocks, S, P0, no_plan(Why, stats(Expanded, _, _)), [max_nodes(2)]),
    assertion(Expanded == 2).

test(node_budget_is_reproducible) :-
    sussman_state(S),
    initial_plan([on(a, b), on(b, c)], P0),
    pop_search(blocks, S, P0, plan(P1, stats(E1, G1, _)), [max_nodes(500)]),
    pop_search(blocks, S, P0, plan(P2, stats(E2, G2, _)), [max_nodes(500)]),
    assertion(P1 =@= P2),
    assertion(E1-G1 == E2-G2).

test(time_limit_in_seconds, Why == time_limit) :-
    sussman_state(S),
    initial_plan([on(a, b), on(b, c)], P0),
    pop_search(blocks, S, P0, no_plan(Why, _), [time_limit(0.0)]).

test(error_negative_time_limit, error(domain_error(non_negative_seconds, -1.5))) :-
    sussman_state(S),
    plan(blocks, S, [on(a, b)], _, [time_limit(-1.5)]).

test(exhausted, Why == exhausted) :-
    initial_plan([on(a, b)], P0),
    pop_search(blocks, [on(a, table), on(b, table), clear(a)], P0, no_plan(Why, _),
               [depth(3)]).

test(search_trace_as_debug_messages, Ns == [1, 2, 3, 4]) :-
    % pop.pl compiles its arithmetic optimised, which would compile
    % debug/3 away; the trace stays: a message for each plan refined,
    % not for the fifth, the plan found
    initial_plan([on(a, b)], P0),
    retractall(user:traced_expansion(_)),
    setup_call_cleanup(
        debug(cpop(search)),
        pop_search(blocks, [on(a, table), on(b, table), clear(a), clear(b)], P0,
                   plan(_, stats(5, _, _)), [depth(4)]),
        nodebug(cpop(search))),
    findall(N, retract(user:traced_expansion(N)), Ns).

test(error_no_preconditions, error(existence_error(preconditions, pop_broken:orphan))) :-
    plan(pop_broken, [], [g], _).

test(error_goal_not_a_fluent, error(domain_error(fluent, flying(a)), _)) :-
    plan(blocks, [on(a, table), clear(a)], [flying(a)], _).

test(error_negative_depth, error(type_error(nonneg, -1))) :-
    plan_with_options([depth(-1)]).

test(error_depth_not_integer, error(type_error(nonneg, six))) :-
    plan_with_options([depth(six)]).

test(error_unknown_domain, error(existence_error(module, no_such_domain))) :-
    plan(no_such_domain, [], [g], _).

:- end_tests(pop).

%   A PDDL task of tests/pddl/, planned from scratch with Options:
%   the search result and the task (module, state, goals).
:- prolog_load_context(directory, Dir),
   asserta(pop_tests_dir(Dir)).

pddl_search(Name, Options, Result, task(D, S, G)) :-
    pop_tests_dir(Dir),
    atomic_list_concat([Dir, '/pddl/', Name], Base),
    file_directory_name(Base, TaskDir),
    atom_concat(TaskDir, '/domain.pddl', DomainFile),
    atom_concat(Base, '.pddl', ProblemFile),
    pddl_load(DomainFile, ProblemFile, D, S, G),
    initial_plan(G, P0),
    pop_search(D, S, P0, Result, [depth(30)|Options]).

%   Result is a plan that solves the task; Expanded its node count, Len
%   its number of steps.
solved(Result, task(D, S, G), Expanded, Len) :-
    Result = plan(Plan, stats(Expanded, _, _)),
    assertion(solves(D, S, G, Plan)),
    plan_steps(Plan, Steps),
    length(Steps, Len).

%   A one-block plan with Options, for the errors of bad options.
plan_with_options(Options) :-
    plan(blocks, [on(a, table), clear(a)], [on(a, table)], _, Options).

:- begin_tests(pop_strategies).

test(defaults_are_astar_add_lcfr) :-
    pddl_search('gripper/p02', [], R0, T),
    pddl_search('gripper/p02', [weight(1), heuristic(add), flaw_order(lcfr)], R1, T1),
    solved(R0, T, E0, L0),
    solved(R1, T1, E1, L1),
    assertion(E0-L0 == E1-L1).

test(addr_reuses_existing_steps) :-
    % hanoi: the moves that free a peg serve several conditions; with
    % reuse counted as free the search expands far fewer plans
    pddl_search('hanoi/p01', [], R0, T0),
    pddl_search('hanoi/p01', [heuristic(addr)], R1, T1),
    solved(R0, T0, E0, L0),
    solved(R1, T1, E1, L1),
    assertion(L1 == L0),
    assertion(E1 * 5 < E0).

test(zlifo_works_on_the_newest_step) :-
    % gripper: LCFR leaves the free/at-robby links to the end and finds
    % a 9-step plan; ZLIFO the optimal 8 steps, in fewer expansions
    pddl_search('gripper/p02', [], R0, T0),
    pddl_search('gripper/p02', [flaw_order(zlifo)], R1, T1),
    solved(R0, T0, E0, L0),
    solved(R1, T1, E1, L1),
    assertion(L0 == 9),
    assertion(L1 == 8),
    assertion(E1 < E0).

test(weighted_astar_is_greedier) :-
    % f = g + 5h: a valid plan, longer than A*'s on gripper
    pddl_search('gripper/p02', [weight(5)], R5, T5),
    pddl_search('gripper/p02', [], R1, T1),
    solved(R5, T5, _, L5),
    solved(R1, T1, _, L1),
    assertion(L5 > L1).

test(strategies_prove_no_plan_within_depth, Whys == [exhausted, exhausted, exhausted, exhausted]) :-
    sussman_state(S),
    initial_plan([on(a, b), on(b, c)], P0),
    findall(Why, ( member(O, [[weight(5)], [heuristic(addr)], [flaw_order(zlifo)],
                              [portfolio([[heuristic(addr), flaw_order(zlifo)], []])]]),
                   pop_search(blocks, S, P0, no_plan(Why, _), [depth(2)|O])
                 ),
            Whys).

test(portfolio_takes_turns) :-
    % LCFR first and ZLIFO in turns of 10 generated plans: ZLIFO's plan
    % (it needs fewer expansions), after some LCFR expansions too, and
    % fewer than LCFR alone needs
    pddl_search('gripper/p02', [flaw_order(zlifo)], RZ, _),
    RZ = plan(PZ, stats(EZ, _, _)),
    pddl_search('gripper/p02', [], plan(_, stats(EL, _, _)), _),
    pddl_search('gripper/p02', [portfolio([[], [flaw_order(zlifo)]]), slice(10)], RP, T),
    solved(RP, T, EP, _),
    RP = plan(PP, _),
    assertion(PP =@= PZ),
    assertion(EP > EZ),
    assertion(EP < EZ + EL).

test(portfolio_strategy_slice) :-
    % LCFR's own turns of 100,000 generated plans, ZLIFO's of 10: LCFR
    % finds its plan in its first turn, as alone
    pddl_search('gripper/p02', [], plan(PL, stats(EL, _, _)), _),
    pddl_search('gripper/p02', [portfolio([[slice(100000)], [flaw_order(zlifo)]]), slice(10)],
                plan(PP, stats(EP, _, _)), _),
    assertion(PP =@= PL),
    assertion(EP == EL).

test(portfolio_first_strategy_first) :-
    pddl_search('gripper/p02', [flaw_order(zlifo)], plan(PZ, stats(EZ, _, _)), _),
    pddl_search('gripper/p02', [portfolio([[flaw_order(zlifo)], []])], plan(PP, stats(EP, _, _)), _),
    assertion(PP =@= PZ),
    assertion(EP == EZ).

test(portfolio_shares_the_node_budget, Why-E == max_nodes-25) :-
    pddl_search('gripper/p02', [portfolio([[], [flaw_order(zlifo)]]), slice(10), max_nodes(25)],
                no_plan(Why, stats(E, _, _)), _).

test(error_weight_below_one, error(domain_error(weight_of_at_least_1, 0.5))) :-
    plan_with_options([weight(0.5)]).

test(error_weight_not_a_number, error(type_error(number, heavy))) :-
    plan_with_options([weight(heavy)]).

test(error_unknown_heuristic, error(domain_error(heuristic, hmax))) :-
    plan_with_options([heuristic(hmax)]).

test(error_unknown_flaw_order, error(domain_error(flaw_order, fifo))) :-
    plan_with_options([flaw_order(fifo)]).

test(error_empty_portfolio, error(domain_error(non_empty_portfolio, []))) :-
    plan_with_options([portfolio([])]).

test(error_bad_strategy_in_portfolio, error(domain_error(flaw_order, fifo))) :-
    plan_with_options([portfolio([[], [flaw_order(fifo)]])]).

test(error_bad_slice, error(type_error(positive_integer, 0))) :-
    plan_with_options([portfolio([[], [flaw_order(zlifo)]]), slice(0)]).

:- end_tests(pop_strategies).

%   The number of plans the first expansion of Plan0 generates (the
%   refinements of the flaw the strategy chose), with Options.
first_children(Domain, State, Plan0, Options, Children) :-
    pop_search(Domain, State, Plan0, no_plan(max_nodes, stats(1, G, _)),
               [max_nodes(1)|Options]),
    Children is G - 1.

unsafe_plan(plan([act(2, kill), act(1, use)], [], [cl(1, g, finish), cl(2, k, finish)],
                 [goal(u, 1), goal(s, 1)], [])).

threats_plan(plan([act(4, kill_m), act(3, make_m), act(2, kill_r), act(1, use)], [3 < 1],
                  [cl(3, m, 1), cl(start, r, 1), cl(1, g, finish), cl(2, k1, finish),
                   cl(4, k2, finish)],
                  [], [])).

%   drop(1) in the plan, its conditions open, done(2) open for finish.
rooms_plan(plan([act(1, drop(1))], [], [cl(1, done(1), finish)],
                [goal(at(b), 1), goal(held(1), 1), goal(done(2), finish)], [])).

rooms_state([at(a), held(1), held(2)]).

:- begin_tests(pop_flaws).

test(lcfr_takes_the_fewest_refinements, N == 1) :-
    % s has one refinement (make_s), u three
    unsafe_plan(P0),
    first_children(pop_unsafe, [], P0, [], N).

test(lcfr_loc_conf_takes_the_unsafe_condition_first, N == 3) :-
    % kill may come before use and deletes u: u is unsafe, worked on
    % first although it has three refinements (make_u(1..3))
    unsafe_plan(P0),
    first_children(pop_unsafe, [], P0, [flaw_order(lcfr_loc_conf)], N).

test(lcfr_loc_conf_without_conflicts_takes_the_newest_step, Ns == [1, 3]) :-
    % nothing is deleted: LCFR takes y of step 1 (one refinement),
    % LCFR-Loc-Conf x of the newest step 2 (three)
    P0 = plan([act(2, need_x), act(1, need_y)], [], [cl(1, gy, finish), cl(2, gx, finish)],
              [goal(y, 1), goal(x, 2)], []),
    findall(N, ( member(O, [lcfr, lcfr_loc_conf]),
                 first_children(pop_local, [], P0, [flaw_order(O)], N)
               ),
            Ns).

test(lcfr_loc_conf_plan, Steps = [kill, make_s, use, make_u(_)]) :-
    initial_plan([g, k], P0),
    pop_search(pop_unsafe, [], P0, plan(P, _), [flaw_order(lcfr_loc_conf)]),
    plan_steps(P, Steps0),
    msort(Steps0, Steps),
    assertion(solves(pop_unsafe, [], [g, k], P)).

test(first_threat_by_default, N == 2) :-
    % the first threat found: kill_m on make_m -> use, which demotion
    % (kill_m before make_m) and promotion (after use) resolve
    threats_plan(P0),
    first_children(pop_threats, [], P0, [], N).

test(threat_with_fewest_resolutions, N == 1) :-
    % kill_r on start -> use: only promotion resolves it
    threats_plan(P0),
    first_children(pop_threats, [], P0, [threat_order(lr)], N).

test(lcfr_loc_conf_threat_with_fewest_resolutions, N == 1) :-
    threats_plan(P0),
    first_children(pop_threats, [], P0, [flaw_order(lcfr_loc_conf)], N).

test(h_add_by_hand, H == 3) :-
    % at(b) 1 (move(a, b)), held(1) 0, done(2) 1 + at(b) 1 + held(2) 0
    rooms_state(S),
    rooms_plan(P),
    plan_estimate(pop_rooms, S, P, add, H).

test(h_ff_counts_a_shared_step_once, H == 2) :-
    % a relaxed plan: move(a, b) for at(b), drop(2) for done(2), whose
    % at(b) the same move supplies
    rooms_state(S),
    rooms_plan(P),
    plan_estimate(pop_rooms, S, P, ff, H).

test(h_ff_counts_an_action_once, Hs == [3, 2]) :-
    % done(2) and visited(b): add 2 + 1; ff drop(2) and one move(a, b),
    % which supports both at(b) and visited(b)
    rooms_state(S),
    initial_plan([done(2), visited(b)], P),
    findall(H, ( member(Heur, [add, ff]),
                 plan_estimate(pop_rooms, S, P, Heur, H)
               ),
            Hs).

test(h_ff_reuses_a_step_of_the_plan, Hs == [3, 2, 2]) :-
    % move(a, b) in the plan may come before drop(1): with reuse (addr,
    % ff) at(b) of drop(1) costs nothing; add counts it (1 + done(2)'s
    % 2); addr and ff are done(2)'s 2: drop(2) and a move
    rooms_state(S),
    P = plan([act(2, move(a, b)), act(1, drop(1))], [], [cl(1, done(1), finish)],
             [goal(at(a), 2), goal(at(b), 1), goal(held(1), 1), goal(done(2), finish)], []),
    findall(H, ( member(Heur, [add, addr, ff]),
                 plan_estimate(pop_rooms, S, P, Heur, H)
               ),
            Hs).

test(h_with_action_costs, Hs == [11, 6]) :-
    % add: at(b) 5 + done(2) (1 + 5); ff: the move 5 and drop(2) 1
    rooms_state(S),
    rooms_plan(P),
    findall(H, ( member(Heur, [add, ff]),
                 plan_estimate(pop_costly, S, P, Heur, H)
               ),
            Hs).

test(action_costs_choose_the_cheaper_plan) :-
    rooms_state(S),
    plan(pop_costly, S, [done(1), done(2)], P, [depth(5)]),
    plan_steps(P, Steps),
    assertion(solves(pop_costly, S, [done(1), done(2)], P)),
    msort(Steps, Sorted),
    assertion(Sorted == [drop(1), drop(2), move(a, b)]).

test(no_effect_steps_kept_by_default, N == 2) :-
    % at(b) by a new move(X, b): move(a, b) and move(b, b)
    initial_plan([at(b)], P0),
    first_children(pop_costly, [at(a)], P0, [], N).

test(no_effect_steps_pruned, N == 1) :-
    % move(b, b) adds the at(b) it needs and adds back what it deletes
    % (in pop_rooms it adds visited(b) too: an effect)
    initial_plan([at(b)], P0),
    first_children(pop_costly, [at(a)], P0, [prune_no_effect(true)], N).

test(a_step_with_an_effect_is_kept, N == 2) :-
    initial_plan([at(b)], P0),
    first_children(pop_rooms, [at(a)], P0, [prune_no_effect(true)], N).

test(greedy_ff_plan, Steps == [drop(1), drop(2), move(a, b)]) :-
    rooms_state(S),
    plan(pop_rooms, S, [done(1), done(2)], P,
         [heuristic(ff), search(greedy), tie_break(work), prune_no_effect(true)]),
    assertion(solves(pop_rooms, S, [done(1), done(2)], P)),
    plan_steps(P, Steps0),
    msort(Steps0, Steps).

test(error_unknown_threat_order, error(domain_error(threat_order, last))) :-
    plan_with_options([threat_order(last)]).

test(error_unknown_search, error(domain_error(search, dfs))) :-
    plan_with_options([search(dfs)]).

test(error_unknown_tie_break, error(domain_error(tie_break, g))) :-
    plan_with_options([tie_break(g)]).

test(error_bad_prune, error(type_error(boolean, yes))) :-
    plan_with_options([prune_no_effect(yes)]).

test(error_estimate_heuristic, error(domain_error(heuristic, hmax))) :-
    rooms_state(S),
    rooms_plan(P),
    plan_estimate(pop_rooms, S, P, hmax, _).

:- end_tests(pop_flaws).

:- begin_tests(pop_forward).

test(forward_plan_orders_only_what_interacts, Os == [1 < 2, 1 < 3]) :-
    % move(a, b) first; the two drops each need at(b) from it and
    % nothing else of each other, so they stay unordered
    rooms_state(S),
    plan(pop_rooms, S, [done(1), done(2)], P, [search(forward)]),
    assertion(solves(pop_rooms, S, [done(1), done(2)], P)),
    assertion(complete_plan(pop_rooms, P)),
    P = plan(As, Os, Ls, Agenda, DC),
    assertion(Agenda-DC == []-[]),
    msort(As, Sorted),
    assertion(Sorted = [act(1, move(a, b)), act(_, drop(_)), act(_, drop(_))]),
    assertion(memberchk(cl(1, at(b), 2), Ls)),
    assertion(memberchk(cl(1, at(b), 3), Ls)).

test(forward_plan_reader_before_deleter, P == plan([act(2, kill_r), act(1, use_r)], [1 < 2],
                                                 [cl(2, g2, finish), cl(1, g1, finish),
                                                  cl(start, r, 1)],
                                                 [], [])) :-
    % use_r reads the r that kill_r deletes: use_r must come first
    plan(pop_promote, [r], [g1, g2], P, [search(forward)]).

test(forward_sussman_anomaly, Len == 3) :-
    sussman_state(S),
    Goals = [on(a, b), on(b, c)],
    plan(blocks, S, Goals, P, [search(forward)]),
    assertion(solves(blocks, S, Goals, P)),
    assertion(complete_plan(blocks, P)),
    plan_steps(P, Steps),
    length(Steps, Len).

test(forward_left_out_of_a_portfolio_for_a_plan_with_steps,
     Steps == [drop(1), drop(2), move(a, b)]) :-
    rooms_state(S),
    rooms_plan(P0),
    pop_search(pop_rooms, S, P0, plan(P, _), [portfolio([[search(forward)], []])]),
    plan_steps(P, Steps0),
    msort(Steps0, Steps).

test(error_forward_alone_for_a_plan_with_steps,
     error(domain_error(forward_searchable_plan, _))) :-
    rooms_state(S),
    rooms_plan(P0),
    pop_search(pop_rooms, S, P0, _, [search(forward)]).

:- end_tests(pop_forward).

%   Domains that change while the process runs: pop.pl keeps what it
%   reads from a domain between calls (per thread) and must see every
%   change.

%   set_domain(+Module, +Clauses): Module's domain is exactly Clauses,
%   as a PDDL task or a test would (re)load it at run time.
set_domain(M, Clauses) :-
    forall(member(PI, [preconditions/2, achieves/2, deletes/2, (<<)/2, static/1]),
           (   dynamic(M:PI),
               PI = N/A,
               functor(H, N, A),
               retractall(M:H)
           )),
    forall(member(C, Clauses), assertz(M:C)).

plan_steps_of(D, State, Goals, Steps) :-
    plan(D, State, Goals, Plan),
    plan_steps(Plan, Steps).

% a preconditions/2 rule: what it reads is no domain predicate
:- dynamic pop_rule:need/2.
pop_rule:preconditions(A, Ps) :- pop_rule:need(A, Ps).
pop_rule:achieves(go, arrived).
pop_rule:deletes(go, blocked).

% a precondition on a fluent that only the state names
pop_extra:preconditions(use_key, [key]).
pop_extra:achieves(use_key, open).

% a test condition of a dynamic predicate
:- dynamic pop_tested:allowed/0.
pop_tested:allowed.
pop_tested:preconditions(go, [allowed]).
pop_tested:achieves(go, there).

%   A domain file: version V of the module pop_file_domain, whose static
%   rule (a body more than `true`) chooses what do/1 may take.
write_domain_file(File, V) :-
    setup_call_cleanup(
        open(File, write, S),
        format(S, ":- module(pop_file_domain, []).~n\c
                   :- use_module(cpop(pop), [op(_, _, _)]).~n\c
                   preconditions(do(X), [choice(X)]).~n\c
                   achieves(do(_), done).~n\c
                   choice(X) << (member(X, [~w]), true).~n", [V]),
        close(S)).

:- begin_tests(pop_domain_cache).

test(reloaded_domain_gives_new_plans) :-
    set_domain(pop_reload, [preconditions(go_a, []), achieves(go_a, at_goal)]),
    plan_steps_of(pop_reload, [], [at_goal], Steps1),
    assertion(Steps1 == [go_a]),
    set_domain(pop_reload, [preconditions(go_b, [ready]), achieves(go_b, at_goal),
                            deletes(go_b, ready)]),
    plan_steps_of(pop_reload, [ready], [at_goal], Steps2),
    assertion(Steps2 == [go_b]),
    % a static relation under the same names, then another one
    set_domain(pop_reload, [preconditions(go(X), [road(X)]), achieves(go(_), at_goal),
                            (road(r1) << true)]),
    plan_steps_of(pop_reload, [], [at_goal], Steps3),
    assertion(Steps3 == [go(r1)]),
    set_domain(pop_reload, [preconditions(go(X), [road(X)]), achieves(go(_), at_goal),
                            (road(r2) << true)]),
    plan_steps_of(pop_reload, [], [at_goal], Steps4),
    assertion(Steps4 == [go(r2)]).

test(reconsulted_domain_file_gives_new_plans,
     [ setup(tmp_file_stream(text, File, S0)),
       cleanup(delete_file(File))
     ]) :-
    close(S0),
    write_domain_file(File, a),
    load_files(File, [if(true), silent(true)]),
    plan_steps_of(pop_file_domain, [], [done], Steps1),
    assertion(Steps1 == [do(a)]),
    write_domain_file(File, b),
    load_files(File, [if(true), silent(true)]),
    plan_steps_of(pop_file_domain, [], [done], Steps2),
    assertion(Steps2 == [do(b)]).

test(preconditions_rule_is_read_on_every_call,
     [ cleanup(retractall(pop_rule:need(_, _)))
     ]) :-
    % go needs a fluent nothing achieves: the heuristic prunes the root
    retractall(pop_rule:need(_, _)),
    assertz(pop_rule:need(go, [blocked])),
    assertion(\+ plan(pop_rule, [], [arrived], _)),
    % now it needs nothing, and the heuristic must know it
    retractall(pop_rule:need(_, _)),
    assertz(pop_rule:need(go, [])),
    plan_steps_of(pop_rule, [], [arrived], Steps),
    assertion(Steps == [go]).

test(state_only_fluents_are_classified_per_call) :-
    plan_steps_of(pop_extra, [key], [open], Steps1),
    assertion(Steps1 == [use_key]),
    assertion(raises(plan(pop_extra, [], [open], _),
                     error(domain_error(fluent, key), _))),
    plan_steps_of(pop_extra, [key], [open], Steps2),
    assertion(Steps2 == [use_key]),
    % more sets of state-only fluents than a thread keeps schemas for
    forall(between(1, 12, I),
           (   atom_concat(junk_, I, Junk),
               plan_steps_of(pop_extra, [Junk, key], [open], StepsI),
               assertion(StepsI == [use_key])
           )),
    assertion(raises(plan(pop_extra, [junk_1], [open], _),
                     error(domain_error(fluent, key), _))).

test(abolished_test_predicate_is_no_condition,
     [ cleanup(( dynamic(pop_tested:allowed/0),
                 retractall(pop_tested:allowed),
                 assertz(pop_tested:allowed) ))
     ]) :-
    plan_steps_of(pop_tested, [], [there], Steps),
    assertion(Steps == [go]),
    abolish(pop_tested:allowed/0),
    assertion(raises(plan(pop_tested, [], [there], _),
                     error(domain_error(fluent, allowed), _))).

test(many_domains_in_one_thread) :-
    numlist(1, 20, Ns),
    forall(member(N, Ns),
           (   atom_concat(pop_many_, N, M),
               set_domain(M, [preconditions(step(N), []), achieves(step(N), reached)])
           )),
    forall(member(N, Ns),
           (   atom_concat(pop_many_, N, M),
               plan_steps_of(M, [], [reached], Steps),
               assertion(Steps == [step(N)])
           )),
    % the first ones again, after the others took their places
    plan_steps_of(pop_many_1, [], [reached], Steps1),
    assertion(Steps1 == [step(1)]).

test(planner_threads_agree_with_the_main_thread) :-
    Problems = [ blocks-p(S0, [on(a, b), on(b, c)]),
                 pop_trucks-p([at(t1, l1), at(t2, m1)], [at(t1, l3), at(t2, m2)]),
                 grid-p([at(c(2, 2))], [at(c(6, 5))])
               ],
    sussman_state(S0),
    maplist([D-p(S, G), R]>>( initial_plan(G, P0),
                              pop_search(D, S, P0, R0, [depth(12)]),
                              R0 = plan(Plan, stats(E, Gen, _)),
                              R = r(Plan, E, Gen)
                            ),
            Problems, Expected),
    findall(Id, ( between(1, 3, _),
                  thread_create(thread_results(Problems, Expected), Id, [])
                ),
            Ids),
    maplist([Id]>>( thread_join(Id, Status),
                    assertion(Status == true)
                  ),
            Ids).

:- end_tests(pop_domain_cache).

%   Each problem twice in a thread of its own, concurrently with the
%   others: the same plans and node counts as in the main thread.
thread_results(Problems, Expected) :-
    forall(between(1, 2, _),
           maplist([D-p(S, G), r(Plan, E, Gen)]>>( initial_plan(G, P0),
                                                   pop_search(D, S, P0, R, [depth(12)]),
                                                   R = plan(Plan1, stats(E1, Gen1, _)),
                                                   Plan1 =@= Plan,
                                                   E1 == E,
                                                   Gen1 == Gen
                                                 ),
                   Problems, Expected)).

% a static relation with more solutions than are proved at once: the
% slot of go(X) waits in the agenda
pop_wait:preconditions(go(X), [slot(X), ready]).
pop_wait:preconditions(prep, []).
pop_wait:achieves(go(_), done).
pop_wait:achieves(prep, ready).
pop_wait:static(slot/1).
pop_wait:slot(X) :- between(1, 20, X).

%   The structures a search node carries, on small plans checked by hand.
%   They are internal to pop.pl, so they are called module-qualified.

:- begin_tests(pop_node).

%   Three blocks: c on a, a and b on the table.
node_state([on(c, a), on(a, table), on(b, table), clear(c), clear(b)]).

node_context(Plan, Ctx) :-
    node_state(S),
    pop:make_context(blocks, S, Plan, Ctx).

test(effects_of_steps_by_hand,
     [Adds, Dels] == [[clear(table)-4, on(a, b)-4, clear(a)-2, on(c, table)-2],
                      [clear(b)-4, on(a, table)-4, clear(table)-2, on(c, a)-2]]) :-
    % step 1 moves c from a to the table (bit 2), step 2 a from the
    % table onto b (bit 4); each atom with the set of its steps, the
    % step indexed last (2) in front
    P = plan([act(2, move(a, table, b)), act(1, move(c, a, table))], [], [], [], []),
    node_context(P, Ctx),
    pop:plan_effects(Ctx, P, effects(eff(Adds, []), eff(Dels, []))).

%   Step 1 moves c from a to the table; on(c, table) is open for finish
%   and for step 1 itself, on(a, b) for finish.
ground_fluents_plan(Ctx, Plan, Effects) :-
    As = [act(1, move(c, a, table))],
    Agenda = [goal(on(c, table), finish), goal(on(a, b), finish), goal(on(c, table), 1)],
    node_context(plan(As, [], [], Agenda, []), Ctx),
    pop:orderings_in(As, [], Ord),
    Plan = plan(As, Ord, [], Agenda, []),
    pop:plan_effects(Ctx, Plan, Effects).

test(h_of_ground_steps_in_one_pass, Hs == [3, 3, 4]) :-
    % on(c, table) for finish: step 1 supplies it, 0; for step 1: no
    % other step, its h_add 1 (move(c, a, table)); on(a, b): 2 (clear(a)
    % 1, then the move); add counts the first on(c, table) too
    ground_fluents_plan(Ctx, Plan, Effects),
    Plan = plan(_, ord(Succ, _), _, Agenda, _),
    Effects = effects(eff(Map, []), _),
    pop:ctx_relaxed(Ctx, h(Costs, _, _, _)),
    pop:ground_fluents_h(Agenda, addr, Ctx, Costs, Map, Succ, 0, H1),
    pop:any_plan_h(Ctx, addr, Plan, Effects, 0, H2),
    pop:plan_h(Ctx, add, node(Plan, [], Effects, 0, _), H3),
    Hs = [H1, H2, H3].

test(h_add_of_a_child_with_its_parents_steps_and_agenda, Hs == [99, 3, 3, 4, 4]) :-
    % a parent of h 99 (not its true h, to tell it): a child sharing its
    % steps and agenda has it with h_add, not with ADDR (3); one with
    % another agenda (without on(c, table) for finish, 3), with a copy
    % of the steps or of the whole plan (4), is costed
    ground_fluents_plan(Ctx, Plan, Effects),
    Plan = plan(As, Ord, Ls, Agenda, DC),
    Parent = parent(Plan, 0, 99),
    Agenda = [_|Fewer],
    duplicate_term(As, AsCopy),
    duplicate_term(Plan, Copy),
    findall(H, ( member(Heur-Child, [add-Plan, addr-Plan,
                                     add-plan(As, Ord, Ls, Fewer, DC),
                                     add-plan(AsCopy, Ord, Ls, Agenda, DC), add-Copy]),
                 pop:child_h(Ctx, Heur, Parent, node(Child, [], Effects, 0, _), H)
               ),
            Hs).

test(lcfr_costs_of_fluents_by_hand, Costs == [3-1, 2-2, 2-3]) :-
    % on(c, table): the moves of c from a and from b, and for finish
    % step 1; on(a, b): the moves of a from the table and from c
    ground_fluents_plan(Ctx, Plan, Effects),
    Plan = plan(_, _, _, Agenda, _),
    pop:effects_index(achieves, Effects, Plan, Adders),
    pop:fluent_flaw_costs(Agenda, 1, Ctx, Adders, Costs),
    findall(C-I, ( nth1(I, Agenda, goal(P, N)),
                   pop:flaw_cost(Ctx, 0, Adders, P, N, C)
                 ),
            General),
    assertion(Costs == General).

test(one_pass_costs_agree_with_the_general_ones) :-
    % the Sussman anomaly, three levels: at every node of ground steps
    % and fluents, h_add, ADDR and the LCFR costs in one pass are those
    % of the general case
    node_state(S),
    initial_plan([on(a, b), on(b, c)], P0),
    pop:make_context(blocks, S, P0, Ctx),
    pop:search_config([heuristic(addr), flaw_order(lcfr)], Cfg),
    once(pop:root_node(Ctx, P0, 10, Root)),
    foldl(expanded_level(Ctx, Cfg), [1, 2, 3], [Root], Last),
    assertion(Last \== []),
    findall(Node, ( member(Node, [Root|Last]),
                    Node = node(plan(As, _, _, _, _), _, effects(eff(_, []), _), 0, _),
                    ground(As)
                  ),
            Nodes),
    assertion(Nodes \== []),
    forall(member(node(Plan, _, Effects, 0, _), Nodes),
           (   Plan = plan(_, ord(Succ, _), _, Agenda, _),
               Effects = effects(eff(Map, []), _),
               pop:ctx_relaxed(Ctx, h(Costs, _, _, _)),
               forall(member(Heur, [add, addr]),
                      (   pop:ground_fluents_h(Agenda, Heur, Ctx, Costs, Map, Succ, 0, H)
                      ->  assertion(pop:any_plan_h(Ctx, Heur, Plan, Effects, 0, H))
                      ;   assertion(\+ pop:any_plan_h(Ctx, Heur, Plan, Effects, 0, _))
                      )),
               pop:effects_index(achieves, Effects, Plan, Adders),
               pop:fluent_flaw_costs(Agenda, 1, Ctx, Adders, LCosts),
               findall(C-I, ( nth1(I, Agenda, goal(P, N)),
                              pop:flaw_cost(Ctx, 0, Adders, P, N, C)
                            ),
                       General),
               assertion(LCosts == General)
           )).

test(conditions_of_a_new_step_by_their_kinds_memoised) :-
    % on/2 and clear/1 are fluents; asked twice (the second time from
    % the memo), the goals of step 3 with the very variables given;
    % with an inequality, the general case: it joins the constraints
    node_context(plan([], [], [], [], []), Ctx),
    forall(between(1, 2, _),
           (   pop:add_conditions(Ctx, [on(X, Y), clear(X)], 3, Agenda, W, [], DC),
               assertion(Agenda == [goal(on(X, Y), 3), goal(clear(X), 3)]),
               assertion(W-DC == 0-[])
           )),
    pop:condition_kinds(Ctx, [on(_, _), clear(_)], Kinds),
    assertion(Kinds == goals(0)),
    pop:add_conditions(Ctx, [on(B, F), F \= table], 2, Agenda2, W2, [], DC2),
    assertion(Agenda2-W2-DC2 == [goal(on(B, F), 2)]-0-[F \= table]).

test(effects_of_a_new_step_merged_into_the_parents) :-
    % the index of a child, its parent's with the new step in front,
    % is the index built from the child's plan; a lifted step is kept
    % apart and found by its effects; steps 1 and 3 both clear a: the
    % first entry of clear(a) has both, step 1's behind it is shadowed
    % (and shared with the parent's index)
    P1 = plan([act(1, move(c, a, table))], [], [], [], []),
    P3 = plan([act(3, move(b, a, c)), act(2, move(_, _, a)), act(1, move(c, a, table))],
              [], [], [], []),
    node_context(P3, Ctx),
    pop:plan_effects(Ctx, P1, E1),
    pop:plan_step_effects(Ctx, 2, P3, E1, E2),
    pop:plan_step_effects(Ctx, 3, P3, E2, E3),
    pop:plan_effects(Ctx, P3, Scratch),
    assertion(E3 =@= Scratch),
    E3 = effects(eff(Adds, Lifted), _),
    assertion(Adds == [clear(a)-10, on(b, c)-8, clear(a)-2, on(c, table)-2]),
    E1 = effects(eff(Adds1, []), _),
    Adds = [_, _|Tail],
    assertion(same_term(Tail, Adds1)),
    assertion(Lifted = [e(2, move(_, _, a))]),
    pop:orderings_in([act(1, x), act(2, y), act(3, z)], [], Ord),
    pop:effects_index(achieves, E3, plan([], Ord, [], [], []), Index),
    pop:effect_step_bits(Ctx, Index, on(_, a), Bits),
    assertion(Bits == 4).

test(waiting_conditions_counted_in_each_child, Ws == [0, [1], [1]]) :-
    % done is a fluent; go(X) brings slot(X), whose 20 solutions are too
    % many to prove at once, and ready: one waits; prep, for ready,
    % brings none
    initial_plan([done], P0),
    pop:make_context(pop_wait, [], P0, Ctx),
    pop:search_config([], Cfg),
    once(pop:root_node(Ctx, P0, 10, Root)),
    Root = node(_, _, _, W0, _),
    findall(N1, pop:refine(Ctx, 10, Cfg, Root, N1), Level1),
    findall(N2, ( member(N1, Level1),
                  pop:refine(Ctx, 10, Cfg, N1, N2)
                ),
            Level2),
    forall(member(node(plan(_, _, _, Agenda, _), _, _, W, _), [Root|Level1]),
           (   pop:waiting_count(Ctx, Agenda, Count),
               assertion(W == Count)
           )),
    maplist([node(_, _, _, W, _), W]>>true, Level1, Ws1),
    maplist([node(_, _, _, W, _), W]>>true, Level2, Ws2),
    sort(Ws2, Ws2Set),
    Ws = [W0, Ws1, Ws2Set].

test(children_of_a_ground_parent_share_its_lists) :-
    % the Sussman anomaly, and a plan of pop_threats whose kill steps
    % threaten the links for use's conditions, three levels: expand/5,
    % which copies only what a child adds, gives the children refine/5
    % gives, in order; a child's steps are its parent's, or a new step
    % in front of them: the very term
    node_state(S),
    initial_plan([on(a, b), on(b, c)], Sussman),
    Kills = plan([act(3, kill_m), act(2, kill_r), act(1, use)], [],
                 [cl(1, g, finish), cl(2, k1, finish), cl(3, k2, finish)],
                 [goal(r, 1), goal(m, 1)], []),
    forall(member(Domain-State-P0, [blocks-S-Sussman, pop_threats-[r]-Kills]),
           (   pop:make_context(Domain, State, P0, Ctx),
               pop:search_config([], Cfg),
               once(pop:root_node(Ctx, P0, 10, Root)),
               foldl(expanded_level(Ctx, Cfg), [1, 2, 3], [Root], Last),
               assertion(Last \== []),
               pop:expand(Ctx, 10, Cfg, Root, Children),
               Root = node(plan(As0, _, _, _, _), _, _, _, _),
               forall(member(node(plan(As, _, _, _, _), _, _, _, _), Children),
                      assertion(( same_term(As, As0)
                                ; As = [_|Tail],
                                  same_term(Tail, As0)
                                )))
           )).

test(threats_to_a_new_link_from_the_deletes_index, Ts == [[threat(4, L), threat(2, L)], []]) :-
    % steps 2 and 4 delete r, 3 does not: both threaten start -> r -> 1
    % while unordered; with use (1) before both, neither does
    L = cl(start, r, 1),
    Steps = [act(4, kill_r), act(3, kill_m), act(2, kill_r), act(1, use)],
    findall(T, ( member(Os, [[], [1 < 2, 1 < 4]]),
                 P = plan(Steps, Os, [L], [], []),
                 pop:make_context(pop_threats, [r], P, Ctx),
                 pop:orderings_in(Steps, Os, Ord),
                 Plan = plan(Steps, Ord, [L], [], []),
                 pop:plan_effects(Ctx, Plan, effects(_, Dels)),
                 pop:new_threats(Ctx, link(L), Plan, Dels, T),
                 findall(T1, pop:link_threat(Ctx, Plan, L, T1), Scan),
                 assertion(T == Scan)
               ),
            Ts).

test(digit_key_by_hand) :-
    % terms are numbered as first met, from each list's end: use 1,
    % kill_r 2, g 3, r 4, m 5; a digit is the number above the step
    % indices (20 bits each, start and finish 0); the head is the lowest
    Steps = [act(2, kill_r), act(1, use)],
    P = plan(Steps, [], [cl(start, r, 1), cl(1, g, finish)], [goal(m, 1)], []),
    pop:make_context(pop_threats, [r], P, Ctx),
    pop:orderings_in(Steps, [], Ord),
    pop:plan_key(Ctx, plan(Steps, Ord, [cl(start, r, 1), cl(1, g, finish)], [goal(m, 1)], []),
                 keys(HAs, HLs, HAg, Succ)),
    % (<< is also pop's static-relation operator: parenthesised)
    assertion(HAs =:= ((2 << 20) \/ 2) \/ (((1 << 20) \/ 1) << 48)),
    assertion(HLs =:= ((4 << 40) \/ 1) \/ (((3 << 40) \/ (1 << 20)) << 68)),
    assertion(HAg =:= (5 << 20) \/ 1),
    assertion(Succ == s(0, 0)),
    % 0 stands for start as a producer, finish as a consumer, nothing
    % else: a link into start gets the SHA1 key
    pop:plan_key(Ctx, plan(Steps, Ord, [cl(1, g, start)], [], []), Other),
    assertion(atom(Other)).

test(keys_tell_plans_apart_up_to_renaming) :-
    % ground plans: digit keys, equal for an equal plan, different when a
    % step index, a link's order or a goal differs; plans with variables:
    % SHA1 keys, equal for a renaming, different for another plan
    P1 = plan([act(2, kill_r), act(1, use)], [], [cl(start, r, 1), cl(1, g, finish)],
              [goal(m, 1)], []),
    Others = [plan([act(3, kill_r), act(1, use)], [], [cl(start, r, 1), cl(1, g, finish)],
                   [goal(m, 1)], []),
              plan([act(2, kill_r), act(1, use)], [], [cl(1, g, finish), cl(start, r, 1)],
                   [goal(m, 1)], []),
              plan([act(2, kill_r), act(1, use)], [], [cl(start, r, 1), cl(1, g, finish)],
                   [goal(m, finish)], [])],
    pop:make_context(pop_threats, [r], P1, Ctx),
    maplist(node_key(Ctx), [P1, P1|Others], [K1, K1Again|OtherKeys]),
    assertion(K1 = keys(_, _, _, _)),
    assertion(K1 == K1Again),
    forall(member(K, OtherKeys), assertion(K \== K1)),
    sort(OtherKeys, Distinct),
    assertion(length(Distinct, 3)),
    L1 = plan([act(1, move(X, Y, table))], [], [cl(1, on(X, table), finish)],
              [goal(on(X, Y), 1)], [X \= Y]),
    copy_term(L1, L2),
    L3 = plan([act(1, move(X, X, table))], [], [cl(1, on(X, table), finish)],
              [goal(on(X, X), 1)], []),
    node_context(L1, BCtx),
    maplist(node_key(BCtx), [L1, L2, L3], [S1, S2, S3]),
    assertion(atom(S1)),
    assertion(S1 == S2),
    assertion(S1 \== S3).

:- end_tests(pop_node).

node_key(Ctx, plan(As, Os, Ls, Agenda, DC), Key) :-
    pop:orderings_in(As, Os, Ord),
    pop:plan_key(Ctx, plan(As, Ord, Ls, Agenda, DC), Key).

%   Level: the children of the nodes of Level0, each node's the same
%   from expand/5 as from refine/5.
expanded_level(Ctx, Cfg, _, Level0, Level) :-
    foldl(expanded_node(Ctx, Cfg), Level0, [], Level).

expanded_node(Ctx, Cfg, Node, Ns0, Ns) :-
    pop:expand(Ctx, 10, Cfg, Node, Children),
    findall(C, pop:refine(Ctx, 10, Cfg, Node, C), Copies),
    assertion(Children =@= Copies),
    append(Ns0, Children, Ns).
