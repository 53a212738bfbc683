:- module(pop,
          [ plan/4,                     % +Domain, +State, +Goals, -Plan
            plan/5,                     % +Domain, +State, +Goals, -Plan, +Options
            pop_search/5,               % +Domain, +State, +Plan0, -Result, +Options
            pop_search_start/5,         % +Domain, +State, +Plan0, +Options, -Search
            pop_search_resume/4,        % +Search0, +Budget, -Result, -Search
            pop_search_restart/4,       % +Search0, +Plan0, +Options, -Search
            plan_estimate/5,            % +Domain, +State, +Plan, +Heuristic, -H
            pddl_search_options/1,      % -Options
            initial_plan/2,             % +Goals, -Plan
            plan_steps/2,               % +Plan, -Actions
            plan_actions/2,             % +Plan, -Steps
            condition_kind/3,           % +Domain, +Condition, -Kind
            complete_plan/2,            % +Domain, +Plan
            op(1150, xfx, <-),
            op(1150, xfx, <<)
          ]).
:- use_module(library(apply), [foldl/4, include/3, exclude/3, maplist/3]).
:- use_module(library(lists), [member/2, append/2, append/3, select/3, nth1/3, nth1/4,
                               reverse/2, last/2]).
:- use_module(library(assoc), [empty_assoc/1, get_assoc/3, put_assoc/4, list_to_assoc/2,
                                assoc_to_values/2]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(heaps), [empty_heap/1, add_to_heap/4, get_from_heap/4, heap_size/2]).
:- use_module(library(pairs), [pairs_values/2, group_pairs_by_key/2]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2]).
:- use_module(library(debug), [debug/3]).
:- use_module(library(yall), [(>>)/2, (>>)/3, (>>)/4, (>>)/5]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).

/** <module> Partial-order planning over a STRIPS domain module

This is the search at the heart of cpop: given a domain, the state that
holds now (the effects of the pseudo-step `start`) and a list of goals (the
preconditions of the pseudo-step `finish`), it finds a partial-order plan
whose every linearisation reaches the goals.  The continuous planner
(continuouspop.pl) calls pop_search/5 on a plan it has repaired; plan/4,5
start from the empty plan.  Nothing here knows of threads, I/O or soccer.

## The domain interface

A domain is a module (it need export nothing; the planner calls it
module-qualified, as `Domain:preconditions(A, Ps)`) answering:

  - `preconditions(?Action, -Preconds)`: Preconds is a list of conditions
    of Action.  Several clauses for one action are alternatives.  An action
    the planner considers (one produced by achieves/2) must unify with the
    head of at least one preconditions/2 clause: otherwise plan/5 raises
    `existence_error(preconditions, Domain:Action)`.
  - `achieves(?Action, ?Effect)`: Action adds the fluent Effect.  The head
    must name the effect's functor (`achieves(move(B,F,T), on(B,T))`): the
    planner reads the heads with clause/2 to learn the fluent predicates.
  - `deletes(?Action, ?Effect)`: Action removes Effect (optional).  A
    deletes/2 clause that specialises the action (a conditional delete) is
    honoured, but a threat from it is resolved by ordering only.
  - `action_cost(+Action, -Cost)` (optional): the cost of a ground
    Action, a number >= 0 (PDDL's `:action-costs`).  When the domain
    defines it, g is the sum of the steps' costs and the heuristics
    count action costs instead of 1 per action; an action it has no
    answer for costs 1.  It changes which plan is cheapest, not which
    plans exist.
  - `Head <- Body` (optional): a *derived relation*.  A condition matching
    Head is replaced by the conditions of Body (a `,`-conjunction or
    `true`); several clauses are alternatives (a search choice).
  - `Head << Body` (optional): a *static relation*, true in every state,
    proved (never achieved) by proving Body; a conjunct of Body is itself
    a static relation (when Domain has `<<` clauses for it) or a Prolog
    goal called in Domain.  `static(Name/Arity)` facts (optional) declare
    ordinary Prolog predicates of Domain as static relations too.

Load `<-` and `<<` as operators with `:- use_module(cpop(pop), [op(_,_,_)])`
(they are xfx 1150, so inside a domain `<<` is not arithmetic shift).

### How a condition is classified

A condition in a precondition list or in the goals is, checked in order:

  1. `X \= Y`: an *inequality*.  Decided at once when X and Y are identical
     (false) or do not unify (true); otherwise kept in the plan's delayed
     constraints and re-checked after every binding.
  2. a *static relation*: its predicate has a `<<` clause in Domain, or
     Domain declares it with static/1.
  3. a *derived relation*: its predicate has a `<-` clause in Domain.
  4. a *fluent*: its predicate is the functor of some achieves/2 or
     deletes/2 clause head, or of an atom of the State.  Fluents become
     open conditions, achieved by Start or by a step.
  5. a *test*: any other goal defined in Domain (builtins included, such
     as `X < Y` or `succ(X, Y)`).
  6. anything else is an error: `domain_error(fluent, Condition)`.

Static relations and tests are never fluents.  They are proved, and a
proof enumerates bindings: as soon as one has at most 16 solutions
(memoised per planning call, so a static relation is computed once per
instantiation pattern, not per node) the plan branches on them at once;
this is how static preconditions bind action parameters early
(`valid_move(P, P1)` with P1 bound gives the neighbours of P1).  A static
relation with more solutions, or a test not yet sufficiently instantiated,
waits in the agenda until bindings narrow it or it is the cheapest flaw.

## The plan term

`plan(As, Os, Ls, Agenda, DC)`, after Poole & Mackworth and the paper:

  - As: the steps, a list of `act(N, Action)`, N a positive integer.  The
    pseudo-steps are named `start` and `finish`.  A new step's index is one
    more than the largest in As, so indices live in the plan term itself.
  - Os: the orderings, an ordered set of `N1 < N2` between step indices,
    always transitively closed.  `start` precedes and `finish` follows
    every step implicitly; such pairs are not listed.
  - Ls: the causal links `cl(From, Fluent, To)`, From a step or `start`,
    To a step or `finish`.
  - Agenda: the open preconditions `goal(Condition, N)`, N a step or
    `finish`: fluents still to be achieved and static relations/tests still
    to be proved.
  - DC: the delayed inequality constraints `X \= Y`.

## Search

Best-first (A*) over partial plans, f = g + h, g the number of steps
(the sum of their action costs when the domain defines action_cost/2),
h the additive heuristic (h_add, VHPOP's ADD) of the open fluent
conditions: the cost of a ground atom is the h_add cost of reaching it
from State in the delete relaxation (an action instance costs its
action cost, 1 by default, plus the sum of its preconditions' costs,
the least over its derivations when there are
several), computed once per planning call by a Dijkstra pass over the
ground actions the reachable atoms enable; an open condition
with variables costs the least of the atoms it unifies with, and the
open conditions of a step whose action has variables cost, together, as
much as those of its cheapest reachable ground instance.  A step with at
most 16 reachable ground instances (that respect the constraints) is
grounded at once, branching on them, just as a cheap static relation is
proved at once; a step with none prunes the plan.  Flaw
selection: threats first; then the open condition with the fewest
refinements (LCFR), newest first among equals.  Threats are resolved by
promotion, demotion and, when the threat exists only under a unification,
separation (an inequality constraint).  Plans seen before (variant) are
pruned.  A plan may hold at most DB steps (the paper's depth bound).

What a planning call reads from the domain alone (the kinds of its
predicates, its action schemas with derived preconditions expanded, its
static rules compiled) is kept between calls, per thread, for as long as
none of the domain's preconditions/2, achieves/2, deletes/2, `<<`, `<-`
and static/1 predicates changes (assert, retract, reconsult, abolish);
a domain with a rule among its preconditions/2, `<<`, `<-` or static/1
clauses (`Head << Body` written as a fact is none) is read afresh on
every call.  Static relations are proved afresh on every
call: they may read anything (the soccer domain's waypoints change every
frame).

That is the default strategy; options choose others (Younes & Simmons'
VHPOP, 2003, has them all):

  - `weight(W)`: weighted A*, f = steps + W*h (VHPOP ran W = 5 at the
    IPC).  Greedier for W > 1, no longer shortest-first.
  - `heuristic(addr)`: h_add with reuse (VHPOP's ADDR): an open
    condition that a step already in the plan adds, and that may come
    before the step needing it, costs nothing, as linking to it adds no
    step.  (h_add counts it again, so it overestimates plans that share
    steps, e.g. one move serving many drops.)
  - `flaw_order(zlifo)`: ZLIFO (Gerevini & Schubert): a forced open
    condition (at most one refinement) first, else the newest.  LCFR
    postpones conditions with many achievers such as `handempty`,
    whose links then conflict in bulk; ZLIFO works on the newest step
    until it is supported.
  - `heuristic(ff)`: the cost of a relaxed plan (FF's heuristic) for
    the open conditions no step of the plan can supply (the reuse of
    ADDR, as in RePOP, Nguyen & Kambhampati 2001): each atom is
    achieved by its best supporter, the reachable ground instance
    adding it whose h_add cost is least, and an action serving several
    atoms is counted once, where h_add counts it for each.
  - `flaw_order(lcfr_loc_conf)`: VHPOP's LCFR-Loc-Conf,
    {n,s,u}LR/{l}LR: among the threats and the *unsafe* open
    conditions (a fluent that a step that may come before its step
    deletes) the one with the fewest refinements, threats first among
    equals; with none of them, the fewest-refinements open condition
    of the newest step (the *local* ones).  It works on the
    interactions between steps (gripper's `free`, `at-robby`) before
    they multiply.
  - `threat_order(lr)`: of several threats, the one with the fewest
    resolutions first (default `first`: the first found).
  - `search(greedy)`: greedy best-first, f = h (default `astar`).
  - `search(forward)`: forward-chaining partial-order planning (after
    Coles, Coles, Fox & Long's POPF, 2010): a search over states from
    State, applying the reachable ground action instances, lazy greedy
    best-first on hFF from the state with FF's helpful actions as
    preferred operators (Richter & Helmert's boosted dual queue); the
    plan it returns orders a step only after the steps it must follow
    (the producers of its preconditions, the readers of what it
    deletes), so it is a partial-order plan like the others' and
    complete_plan/2 holds for it.  It ignores the other options but
    depth, counts steps, not action costs, and applies only to a plan
    without steps, links or constraints whose goals are ground fluents,
    in a domain whose reachable instances and their effects are ground:
    in a portfolio it is left out otherwise.  It searches a state once,
    so when the depth bound has cut a path, running out of states
    proves nothing: in a portfolio the other strategies go on; alone,
    it ends as `exhausted`.
  - `tie_break(work)`: among plans of equal f, the one with the least
    work left first, its open conditions and threats counted (after
    VHPOP's ADDR_WORK); default `h`, the least h.
  - `prune_no_effect(true)`: a ground step whose effects change no
    state it applies in (each add among its preconditions, each delete
    added again, such as a move from a room to itself) prunes the
    plan; no plan needs one.  For the whole call, every strategy.
  - `portfolio([Strategy, ...])`: several strategies (each a list of the
    options above, on top of the others) take turns, each until it has
    generated `slice(N)` more plans (default 2000; a strategy's own
    slice(N) gives its turns another length), resumed where it
    stopped, the node budget shared; the first
    plan found wins and one strategy exhausting its space (each is
    complete within DB) proves there is none.  pddl_search_options/1
    gives the portfolio bin/cpop plan uses for PDDL.
*/

%   Arithmetic (is/2, the comparisons) compiled to virtual-machine
%   instructions, not calls: the search does it at every step of its
%   bit sets and keys, a tenth of its time as calls.  The flag holds
%   for this file only; it also compiles debug/3 away, so search/8,
%   which has the search trace (debug topic cpop(search)), is compiled
%   without it.
:- set_prolog_flag(optimise, true).

:- meta_predicate
    plan(:, +, +, -),
    plan(:, +, +, -, +),
    pop_search(:, +, +, -, +),
    pop_search_start(:, +, +, +, -),
    plan_estimate(:, +, +, +, -).

eager_solutions_limit(16).

                 /*******************************
                 *            PUBLIC            *
                 *******************************/

%!  plan(:Domain, +State, +Goals, -Plan) is semidet.
%
%   As plan/5 with default options.

plan(Domain, State, Goals, Plan) :-
    plan(Domain, State, Goals, Plan, []).

%!  plan(:Domain, +State, +Goals, -Plan, +Options) is semidet.
%
%   Plan is a plan term reaching Goals (a list of conditions) from State
%   (a list of ground atoms, the atoms holds(P, init) of the paper).
%   Fails cleanly when there is none within the options' limits:
%
%     - depth(+DB): at most DB steps (default 30);
%     - time_limit(+Seconds): give up after Seconds of search;
%     - max_nodes(+N): give up after expanding N partial plans;
%     - weight(+W): f = g + W*h, W a number >= 1 (default 1);
%     - heuristic(+H): `add` (default), `addr` or `ff`;
%     - flaw_order(+F): `lcfr` (default), `zlifo` or `lcfr_loc_conf`;
%     - threat_order(+T): `first` (default) or `lr`;
%     - search(+S): `astar` (default), `greedy` or `forward`;
%     - tie_break(+T): `h` (default) or `work`;
%     - prune_no_effect(+Bool): prune steps without effect (default
%       false);
%     - portfolio(+Strategies): a non-empty list of option lists
%       (weight, heuristic, flaw_order, threat_order, search,
%       tie_break, slice) searched in turns;
%     - slice(+N): a turn of the portfolio lasts until its strategy
%       has generated N more partial plans (default 2000); given in a
%       strategy of the portfolio, the length of that strategy's turns.
%
%   See "Search" in the module header.
%
%   @error existence_error(module, Domain) if Domain is not loaded.
%   @error type_error(nonneg, DB) if DB is not a non-negative integer.
%   @error domain_error(non_negative_seconds, T) for a negative time limit.
%   @error domain_error(weight_of_at_least_1, W), domain_error(heuristic, H),
%   domain_error(flaw_order, F), domain_error(threat_order, T),
%   domain_error(search, S), domain_error(tie_break, T) or
%   domain_error(non_empty_portfolio, []) for a bad strategy option;
%   domain_error(forward_searchable_plan, Plan0) when every strategy is
%   search(forward) and it does not apply to Plan0;
%   type_error(boolean, B) for a bad prune_no_effect(B); type_error(number, W) for a weight that
%   is no number; type_error(positive_integer, N) for a bad slice.
%   @error domain_error(fluent, Goal) if a goal is no condition of Domain.
%   @error existence_error(preconditions, Domain:Action) if an action has
%   no preconditions/2 clause.

plan(Domain, State, Goals, Plan, Options) :-
    must_be(list, Goals),
    initial_plan(Goals, Plan0),
    pop_search(Domain, State, Plan0, Result, Options),
    Result = plan(Plan, _Stats).

%!  initial_plan(+Goals, -Plan) is det.
%
%   Plan is the empty plan whose agenda holds Goals as preconditions of
%   finish.

initial_plan(Goals, plan([], [], [], Agenda, [])) :-
    must_be(list, Goals),
    maplist([G, goal(G, finish)]>>true, Goals, Agenda).

%!  pop_search(:Domain, +State, +Plan0, -Result, +Options) is det.
%
%   Complete the partial plan Plan0 from State: the core of plan/5 and of
%   the continuous planner's solve_open_preconditions.  Plan0's agenda
%   may hold any conditions (they are classified as above); its threats
%   are found afresh.  Result is `plan(Plan, Stats)` or `no_plan(Reason,
%   Stats)`, Reason one of `exhausted` (no plan within the depth bound),
%   `time_limit` or `max_nodes`.  Stats is `stats(Expanded, Generated,
%   Seconds)`.  Options as plan/5.
%
%   @error as plan/5.

pop_search(Domain, State, Plan0, Result, Options) :-
    option(time_limit(TimeLimit), Options, inf),
    option(max_nodes(MaxNodes), Options, inf),
    pop_search_start(Domain, State, Plan0, Options, Search),
    pop_search_resume(Search, budget(MaxNodes, TimeLimit), Result0, _),
    (   Result0 = paused(Why, Stats)
    ->  Result = no_plan(Why, Stats)
    ;   Result = Result0
    ).

                 /*******************************
                 *       RESUMABLE SEARCH       *
                 *******************************/

%!  pop_search_start(:Domain, +State, +Plan0, +Options, -Search) is det.
%
%   Search is pop_search/5's search for a completion of Plan0 from State,
%   not yet begun: pop_search_resume/4 runs it in pieces, each bounded by
%   nodes or time, each going on exactly where the last one stopped.
%   Options as plan/5 (time_limit and max_nodes are ignored here: they
%   are the budget of a piece).
%
%   @error as plan/5.

pop_search_start(Domain0, State, Plan0, Options, Search) :-
    get_time(T0),
    strip_module(Domain0, _, Domain),
    must_be(list, State),
    must_be(list, Options),
    must_be(plan, Plan0),
    make_context(Domain, State, Plan0, Ctx),
    context_search(Ctx, T0, Plan0, Options, Search).

%!  pop_search_restart(+Search0, +Plan0, +Options, -Search) is det.
%
%   Search is a new search, as pop_search_start/5 makes, for a completion
%   of Plan0 from the state of Search0, in the same domain: what was
%   computed from the domain and that state for Search0 (the context) is
%   shared, not computed again.
%
%   @error as plan/5.

pop_search_restart(search(Ctx, _, _, _, _, _), Plan0, Options, Search) :-
    get_time(T0),
    must_be(list, Options),
    must_be(plan, Plan0),
    check_agenda(Ctx, Plan0),
    context_search(Ctx, T0, Plan0, Options, Search).

context_search(Ctx0, T0, Plan0, Options, Search) :-
    option(prune_no_effect(Prune), Options, false),
    must_be(boolean, Prune),
    set_prune_of_ctx(Prune, Ctx0, Ctx),
    option(depth(DB), Options, 30),
    must_be(nonneg, DB),
    findall(Node, root_node(Ctx, Plan0, DB, Node), Roots),
    option(portfolio(Strategies), Options, [[]]),
    must_be(list(list), Strategies),
    (   Strategies == []
    ->  domain_error(non_empty_portfolio, Strategies)
    ;   true
    ),
    foldl(start_run(Ctx, Roots, Options), Strategies, Runs, []),
    (   Runs == []
    ->  domain_error(forward_searchable_plan, Plan0)
    ;   true
    ),
    (   Runs = [_]
    ->  Slice = inf
    ;   option(slice(Slice), Options, 2000),
        must_be(positive_integer, Slice)
    ),
    get_time(T1),
    Seconds is T1 - T0,
    Search = search(Ctx, DB, Slice, turn(none), Runs, Seconds).

%!  pop_search_resume(+Search0, +Budget, -Result, -Search) is det.
%
%   Go on with Search0 (of pop_search_start/5 or of the last
%   pop_search_resume/4) for at most Budget, `budget(MaxNodes, Seconds)`
%   (either may be `inf`), more.  Result is `plan(Plan, Stats)`,
%   `no_plan(exhausted, Stats)` or, when the budget is spent first,
%   `paused(max_nodes, Stats)` or `paused(time_limit, Stats)`; Search is
%   what is left to search.  Stats, `stats(Expanded, Generated,
%   Seconds)`, count the whole search so far, every piece: a search run
%   in pieces expands exactly the plans, in the same order, that it
%   expands in one piece.  Search0 is used up (its set of plans seen is
%   updated in place): resume Search, not Search0.
%
%   With several strategies (portfolio/1), each takes turns of slice(N)
%   plans generated, resumed where it stopped, the node budget shared;
%   the first plan found wins, and one strategy exhausting its space
%   (each is complete within the depth bound) proves there is none.
%
%   @error domain_error(non_negative_seconds, T) for a negative time;
%   type_error(nonneg, N) for a bad node budget.

pop_search_resume(Search0, budget(MaxNodes, TimeLimit), Result, Search) :-
    get_time(T0),
    (   TimeLimit == inf
    ->  Deadline = inf
    ;   must_be(number, TimeLimit),
        (   TimeLimit >= 0
        ->  true
        ;   domain_error(non_negative_seconds, TimeLimit)
        ),
        Deadline is T0 + TimeLimit
    ),
    Search0 = search(Ctx, DB, Slice, Turn0, Runs0, Seconds0),
    runs_counts(Runs0, counts(Expanded0, _)),
    (   MaxNodes == inf
    ->  NodeEnd = inf
    ;   must_be(nonneg, MaxNodes),
        NodeEnd is Expanded0 + MaxNodes
    ),
    turns(Runs0, Ctx, DB, Slice, Turn0, limits(NodeEnd, Deadline), Outcome, Runs, Turn),
    get_time(T1),
    Seconds is Seconds0 + T1 - T0,
    Search = search(Ctx, DB, Slice, Turn, Runs, Seconds),
    runs_counts(Runs, counts(E, G)),
    outcome_result(Outcome, stats(E, G, Seconds), Result).

%   The front run searches until its turn ends (it has generated up to
%   turn(GenEnd)) and goes to the back, or until the budget is spent
%   (it stays in front, its turn unfinished).  Without a deadline a
%   search/8 call runs until one of those; with one, it expands one plan
%   and the clock is read.
turns(Runs0, Ctx, DB, Slice, Turn0, Limits, Outcome, Runs, Turn) :-
    Runs0 = [Run0|Rest],
    Run0 = run(_, Heap0, _, _, _),
    (   Heap0 == done
    ->  % a forward run that ran out of states without a proof
        (   forall(member(run(_, H, _, _, _), Rest), H == done)
        ->  Outcome = none(exhausted),
            Runs = Runs0,
            Turn = Turn0
        ;   append(Rest, [Run0], Runs1),
            turns(Runs1, Ctx, DB, Slice, turn(none), Limits, Outcome, Runs, Turn)
        )
    ;   run_turn(Runs0, Ctx, DB, Slice, Turn0, Limits, Outcome, Runs, Turn)
    ).

run_turn(Runs0, Ctx, DB, Slice, Turn0, Limits, Outcome, Runs, Turn) :-
    Runs0 = [run(Cfg, Heap0, Seq0, Seen, Counts0)|Rest],
    Counts0 = counts(E0, G0),
    (   Turn0 = turn(none)
    ->  (   Slice == inf
        ->  GenEnd = inf
        ;   cfg_slice(Cfg, RunSlice),
            GenEnd is G0 + RunSlice
        )
    ;   Turn0 = turn(GenEnd)
    ),
    Limits = limits(NodeEnd, Deadline),
    runs_counts(Runs0, counts(Total0, _)),
    (   NodeEnd == inf
    ->  End0 = inf
    ;   End0 is E0 + NodeEnd - Total0
    ),
    (   Deadline == inf
    ->  End = End0
    ;   End is min(E0 + 1, End0)
    ),
    (   Seen = fseen(_, _, _)
    ->  forward_search(Heap0, Seq0, Ctx, limits(DB, inf, End, GenEnd), Seen, Counts0, Out)
    ;   search(Heap0, Seq0, Ctx, Cfg, limits(DB, inf, End, GenEnd), Seen, Counts0, Out)
    ),
    (   Out = paused(Heap, Seq, Counts)
    ->  Run = run(Cfg, Heap, Seq, Seen, Counts),
        Counts = counts(_, G),
        (   G >= GenEnd
        ->  append(Rest, [Run], Runs1),
            Turn1 = turn(none)
        ;   Runs1 = [Run|Rest],
            Turn1 = turn(GenEnd)
        ),
        runs_counts(Runs1, counts(Total, _)),
        (   NodeEnd \== inf,
            Total >= NodeEnd
        ->  Outcome = paused(max_nodes),
            Runs = Runs1,
            Turn = Turn1
        ;   Deadline \== inf,
            get_time(Now),
            Now > Deadline
        ->  Outcome = paused(time_limit),
            Runs = Runs1,
            Turn = Turn1
        ;   turns(Runs1, Ctx, DB, Slice, Turn1, Limits, Outcome, Runs, Turn)
        )
    ;   Out =.. [Kind, What, Counts],
        Runs = [run(Cfg, Heap0, Seq0, Seen, Counts)|Rest],
        Turn = Turn0,
        Outcome =.. [Kind, What]
    ).

%!  plan_estimate(:Domain, +State, +Plan, +Heuristic, -H) is semidet.
%
%   H is the estimate the search ranks Plan by with Heuristic (`add`,
%   `addr` or `ff`, see the module header) from State: the cost still
%   to pay for Plan's open conditions.  Fails when one of them cannot
%   be reached.
%
%   @error domain_error(heuristic, Heuristic) for another heuristic;
%   otherwise as pop_search/5.

plan_estimate(Domain0, State, Plan, Heuristic, H) :-
    strip_module(Domain0, _, Domain),
    must_be(list, State),
    must_be(plan, Plan),
    one_of(Heuristic, [add, addr, ff], heuristic),
    make_context(Domain, State, Plan, Ctx),
    Plan = plan(As, Os, Ls, Agenda, DC),
    orderings_in(As, Os, Ord),
    Plan1 = plan(As, Ord, Ls, Agenda, DC),
    plan_effects(Ctx, Plan1, Effects),
    waiting_count(Ctx, Agenda, W),
    plan_h(Ctx, Heuristic, node(Plan1, [], Effects, W, _), H).

%!  pddl_search_options(-Options) is det.
%
%   The pop_search/5 options bin/cpop plan searches a PDDL task with
%   when no strategy is given: a portfolio, and no step without effect.
%   Chosen on the IPC problems of bench/ipc (bench/bench_pddl.py):
%   forward chaining first (it solves blocks, depot and gripper
%   problems none of the plan-space strategies solves in 20,000
%   expansions), with turns of 100,000 plans generated (one of its
%   plans costs a tenth of a plan-space one or less; depot 05 takes
%   it 45,000, 9 CPU s, where turns of 20,000 gave the plan-space
%   strategies 4 CPU s in between), then the plan-space strategies,
%   which also complete plans that already have steps (the continuous
%   agent's repairs), where forward chaining does not apply.

pddl_search_options([portfolio(Portfolio), prune_no_effect(true)]) :-
    pddl_portfolio(Portfolio).

pddl_portfolio([ [search(forward), slice(100000)],
                 [flaw_order(lcfr_loc_conf), threat_order(lr)],
                 [heuristic(addr), flaw_order(zlifo)],
                 []
               ]).

%   run(Cfg, Heap, Seq, Seen, Counts): one strategy's search, its open
%   list holding the roots.  Each strategy has its own set of plans
%   seen, a trie of their keys (plan_key/3): a plan one strategy has
%   queued is not thereby done for another.
%   A forward run (search(forward)) keeps fseen(Task, Reached, Closed)
%   in the place of Seen (see "Forward chaining"); one whose task does not
%   apply to the plan is left out.
start_run(Ctx, Roots, Options, Strategy, Runs0, Runs) :-
    append(Strategy, Options, StrategyOptions),
    search_config(StrategyOptions, Cfg),
    (   cfg_search(Cfg, forward)
    ->  (   forward_task(Ctx, Roots, Task)
        ->  start_forward(Task, Heap, Seq, Seen),
            Runs0 = [run(Cfg, Heap, Seq, Seen, counts(0, 1))|Runs]
        ;   Runs0 = Runs
        )
    ;   empty_heap(Heap0),
        trie_new(Seen),
        foldl(push_node(Ctx, Cfg, Seen, none), Roots, Heap0-0, Heap-Seq),
        length(Roots, NRoots),
        Runs0 = [run(Cfg, Heap, Seq, Seen, counts(0, NRoots))|Runs]
    ).

runs_counts(Runs, counts(E, G)) :-
    foldl([run(_, _, _, _, counts(E1, G1)), E0-G0, E2-G2]>>( E2 is E0 + E1,
                                                             G2 is G0 + G1
                                                           ),
          Runs, 0-0, E-G).

%   A strategy, from the options, checked: a record (cfg_weight/2 and
%   friends) of the options weight, heuristic, flaw_order,
%   threat_order, search, tie_break and slice (the length of its turns
%   in a portfolio).
:- record cfg(weight, heuristic, flaw_order, threat_order, search, tie_break, slice).

search_config(Options, Cfg) :-
    option(weight(W), Options, 1),
    must_be(number, W),
    (   W >= 1
    ->  true
    ;   domain_error(weight_of_at_least_1, W)
    ),
    option(heuristic(Heur), Options, add),
    one_of(Heur, [add, addr, ff], heuristic),
    option(flaw_order(Flaw), Options, lcfr),
    one_of(Flaw, [lcfr, zlifo, lcfr_loc_conf], flaw_order),
    option(threat_order(Threats), Options, first),
    one_of(Threats, [first, lr], threat_order),
    option(search(Search), Options, astar),
    one_of(Search, [astar, greedy, forward], search),
    option(tie_break(Tie), Options, h),
    one_of(Tie, [h, work], tie_break),
    option(slice(Slice), Options, 2000),
    must_be(positive_integer, Slice),
    make_cfg([weight(W), heuristic(Heur), flaw_order(Flaw), threat_order(Threats),
              search(Search), tie_break(Tie), slice(Slice)], Cfg).

one_of(X, Xs, What) :-
    (   memberchk(X, Xs)
    ->  true
    ;   domain_error(What, X)
    ).

outcome_result(found(Plan), Stats, plan(Plan, Stats)).
outcome_result(none(Why), Stats, no_plan(Why, Stats)).
outcome_result(paused(Why), Stats, paused(Why, Stats)).

:- multifile error:has_type/2.
error:has_type(plan, plan(As, Os, Ls, Agenda, DC)) :-
    is_list(As), is_list(Os), is_list(Ls), is_list(Agenda), is_list(DC).

%!  plan_steps(+Plan, -Actions) is det.
%
%   Actions is one linearisation of Plan's steps (the original's seq/2):
%   every ordering of Plan holds in it.

plan_steps(Plan, Actions) :-
    plan_actions(Plan, Steps),
    maplist([act(_, A), A]>>true, Steps, Actions).

%!  plan_actions(+Plan, -Steps) is det.
%
%   As plan_steps/2, but Steps keeps the `act(N, Action)` terms.  Os is
%   transitively closed, so a step with fewer predecessors never follows
%   one with more: sorting on that count linearises the plan.

plan_actions(plan(As, Os, _, _, _), Steps) :-
    maplist(keyed_by_predecessors(Os), As, Keyed),
    msort(Keyed, Sorted),
    pairs_values(Sorted, Steps).

keyed_by_predecessors(Os, act(N, A), k(Count, N)-act(N, A)) :-
    aggregate_all(count, member(_ < N, Os), Count).

%!  complete_plan(+Domain, +Plan) is semidet.
%
%   Plan has no flaw: no open precondition, no threat, no violated
%   constraint.  Cheap (no heuristic is computed): the continuous planner
%   tests it before it searches.

complete_plan(Domain, Plan) :-
    Plan = plan(As, Os, Ls, [], DC),
    check_constraints(DC, _),
    orderings_in(As, Os, Ord),
    domain_deletes(Domain, Deletes),
    trie_new(Memo),
    make_ctx([domain(Domain), deletes(Deletes), memo(Memo)], Ctx),
    all_threats(Ctx, plan(As, Ord, Ls, [], DC), []).

%!  condition_kind(+Domain, +Condition, -Kind) is det.
%
%   Kind is how the planner treats Condition in Domain: `inequality`,
%   `static`, `derived`, `fluent` or `test` (see the module header).
%   Classifies against Domain alone (no state atoms).
%
%   @error domain_error(fluent, Condition) for none of these.

condition_kind(Domain, Condition, Kind) :-
    domain_kinds(Domain, [], Kinds),
    make_ctx([domain(Domain), kinds(Kinds), rules(none)], Ctx),
    classify(Ctx, Condition, Kind).

                 /*******************************
                 *           CONTEXT            *
                 *******************************/

%   The context: everything fixed for one planning call, a record
%   (ctx_domain/2 and friends):
%
%     - domain: the domain module;
%     - kinds: the condition kinds by predicate (an assoc);
%     - start: the start atoms by predicate (an assoc);
%     - relaxed: h(Costs, ByPI, Actions, Achievers), the relaxed
%       reachability pass (relaxed_costs/4);
%     - memo: a trie of static-relation solutions and other memoised
%       answers, each under a key of its own;
%     - rules: the static rules compiled for the domain (static_rules/3),
%       or `none`;
%     - deletes: true when the domain defines deletes/2, else false;
%     - costs: true when the domain defines action_cost/2, else false;
%     - prune: true when steps without effect are pruned (option
%       prune_no_effect(true)), else false.
%
%   What depends on the domain alone (the domain check, the kinds its
%   clauses give, its static rules, its action schemas and their
%   triggers) is the larger part of building a context for the small
%   problems the soccer planners solve every frame, so it is kept
%   between calls, per thread (planner threads then share nothing and
%   need no lock), in domain_cache/4, static_rule/3, static_head/2,
%   schema_cache/5, schema_trigger/6 and schema_free/4.  An entry is
%   valid while its stamp is: the generation of the last change to each
%   predicate the entry was read from (domain_stamp/2).  Domains are
%   (re)loaded and changed at run time (PDDL tasks, tests), and a stamp
%   sees every assert, retract, reconsult and abolish.  A stamp cannot
%   see what the body of a clause of those predicates reads, so a domain
%   whose preconditions/2, `<<`, `<-` or static/1 clauses are not all
%   facts (`Head << Body` written as a fact is one) is never cached.
%   What static relations and tests read is no obstacle: they are proved
%   on every call.

:- thread_local
    domain_cache/4,                     % Domain, Stamp, Kinds, Rules
    static_rule/3,                      % RulesId, Ctx, Head (a rule)
    static_head/2,                      % RulesId, Head
    schema_cache/5,                     % Domain, Stamp, ExtraFluents, Tests, SchemasId
    schema_trigger/6,                   % SchemasId, Atom, Action, OtherFluents, Checks, Effects
    schema_free/4.                      % SchemasId, Action, Checks, Effects

%   The most domains a thread keeps: each PDDL task is a domain module
%   of its own, and a bench loads hundreds.
domain_cache_size(16).

make_context(Domain, State, Plan0, Ctx) :-
    check_domain(Domain),
    domain_stamp(Domain, Stamp),
    checked_domain_kinds(Domain, Stamp, DomainKinds, Rules),
    must_be(list(callable), State),
    state_kinds(State, DomainKinds, Extra, Kinds),
    domain_deletes(Domain, Deletes),
    domain_costs(Domain, Costs),
    make_ctx([domain(Domain), kinds(Kinds), start(Start), relaxed(H), memo(Memo),
              rules(Rules), deletes(Deletes), costs(Costs)], Ctx),
    trie_new(Memo),
    index_atoms(State, Start),
    check_agenda(Ctx, Plan0),
    domain_schemas(Ctx, Stamp, Extra, Schemas, Kept),
    (   Kept == true
    ->  relaxed_costs(Ctx, Schemas, State, H)
    ;   setup_call_cleanup(true,
                           once(relaxed_costs(Ctx, Schemas, State, H)),
                           forget_schemas(Schemas))
    ).

:- record ctx(domain, kinds, start, relaxed, memo, rules, deletes, costs, prune=false).

domain_deletes(Domain, Deletes) :-
    (   current_predicate(Domain:deletes/2)
    ->  Deletes = true
    ;   Deletes = false
    ).

domain_costs(Domain, Costs) :-
    (   current_predicate(Domain:action_cost/2)
    ->  Costs = true
    ;   Costs = false
    ).

%   What is checked on every call (cheap); the rest of the domain check
%   is done with the kinds, once per stamp.
check_domain(Domain) :-
    must_be(atom, Domain),
    (   current_module(Domain)
    ->  true
    ;   existence_error(module, Domain)
    ),
    forall(member(PI, [preconditions/2, achieves/2]),
           (   current_predicate(Domain:PI)
           ->  true
           ;   existence_error(procedure, Domain:PI)
           )).

%   The kinds Domain's clauses give, after checking that every action
%   that adds something has preconditions, and its compiled static
%   rules.
checked_domain_kinds(Domain, Stamp, Kinds, Rules) :-
    (   domain_cache(Domain, Stamp, Kinds0, Rules0)
    ->  Kinds = Kinds0,
        Rules = Rules0
    ;   forall(clause(Domain:achieves(A, _), _),
               must_have_preconditions(Domain, A)),
        domain_kinds(Domain, [], Kinds),
        forget_domain(Domain),
        (   cacheable_domain(Domain)
        ->  static_rules(Domain, Kinds, Rules),
            remember_domain(Domain, Stamp, Kinds, Rules)
        ;   Rules = none
        )
    ).

%   stamp(Generation, ...) of the predicates a cache entry is read from;
%   `none` for one that is not defined.  current_predicate/1 comes first
%   because predicate_property/2 would try to autoload a missing one.
domain_stamp(Domain, Stamp) :-
    Stamp = stamp(G1, G2, G3, G4, G5, G6),
    predicate_generation(Domain, preconditions(_, _), G1),
    predicate_generation(Domain, achieves(_, _), G2),
    predicate_generation(Domain, deletes(_, _), G3),
    predicate_generation(Domain, (_ << _), G4),
    predicate_generation(Domain, (_ <- _), G5),
    predicate_generation(Domain, static(_), G6).

predicate_generation(Domain, Head, G) :-
    functor(Head, Name, Arity),
    (   current_predicate(Domain:Name/Arity),
        predicate_property(Domain:Head, last_modified_generation(G0))
    ->  G = G0
    ;   G = none
    ).

%   A new entry replaces the domain's old ones (forget_domain/1); the
%   oldest domain goes when the thread has too many.
remember_domain(Domain, Stamp, Kinds, Rules) :-
    domain_cache_size(Max),
    (   aggregate_all(count, domain_cache(_, _, _, _), N),
        N >= Max,
        domain_cache(Oldest, _, _, _)
    ->  forget_domain(Oldest)
    ;   true
    ),
    assertz(domain_cache(Domain, Stamp, Kinds, Rules)).

forget_domain(Domain) :-
    forall(retract(domain_cache(Domain, _, _, Rules)),
           (   Rules = rules(Id)
           ->  retractall(static_rule(Id, _, _)),
               retractall(static_head(Id, _))
           ;   true
           )),
    forall(retract(schema_cache(Domain, _, _, _, Schemas)),
           forget_schemas(Schemas)).

forget_schemas(Id) :-
    retractall(schema_trigger(Id, _, _, _, _, _)),
    retractall(schema_free(Id, _, _, _)).

cacheable_domain(Domain) :-
    facts_only(Domain, (_ << _)),
    facts_only(Domain, preconditions(_, _)),
    facts_only(Domain, (_ <- _)),
    facts_only(Domain, static(_)).

facts_only(Domain, Head) :-
    functor(Head, Name, Arity),
    (   current_predicate(Domain:Name/Arity)
    ->  forall(clause(Domain:Head, Body), Body == true)
    ;   true
    ).

check_agenda(Ctx, plan(_, _, _, Agenda, _)) :-
    forall(member(goal(C, _), Agenda),
           (   must_be(callable, C),
               classify(Ctx, C, _)
           )).

domain_kinds(Domain, State, Kinds) :-
    findall(PI-static, rule_head_pi(Domain, (<<), PI), Statics1),
    findall(PI-static, declared_static(Domain, PI), Statics2),
    findall(PI-derived, rule_head_pi(Domain, (<-), PI), Derived),
    findall(PI-fluent, effect_pi(Domain, PI), Fluents1),
    findall(PI-fluent, (member(S, State), pi_of(S, PI)), Fluents2),
    append([Statics1, Statics2, Derived, Fluents1, Fluents2], Pairs),
    empty_assoc(Kinds0),
    foldl(put_kind, Pairs, Kinds0, Kinds).

%   The kinds of a call: the domain's, and the predicates of State atoms
%   the domain does not classify (Extra, ordered) as fluents, as
%   domain_kinds/3 would give them.
state_kinds(State, DomainKinds, Extra, Kinds) :-
    state_extra_fluents(State, DomainKinds, Extra0),
    (   Extra0 == []
    ->  Extra = [],
        Kinds = DomainKinds
    ;   sort(Extra0, Extra),
        foldl([PI, K0, K]>>put_assoc(PI, K0, fluent, K), Extra, DomainKinds, Kinds)
    ).

state_extra_fluents([], _, []).
state_extra_fluents([S|Ss], Kinds, Extra) :-
    pi_of(S, PI),
    (   get_assoc(PI, Kinds, _)
    ->  Extra = Extra1
    ;   Extra = [PI|Extra1]
    ),
    state_extra_fluents(Ss, Kinds, Extra1).

%   The first kind found for a predicate wins: static, derived, fluent.
put_kind(PI-Kind, Kinds0, Kinds) :-
    (   get_assoc(PI, Kinds0, _)
    ->  Kinds = Kinds0
    ;   put_assoc(PI, Kinds0, Kind, Kinds)
    ).

rule_head_pi(Domain, Op, PI) :-
    Head =.. [Op, H, _],
    current_predicate(Domain:Op/2),
    clause(Domain:Head, _),
    nonvar(H),
    pi_of(H, PI).

declared_static(Domain, PI) :-
    current_predicate(Domain:static/1),
    Domain:static(PI).

effect_pi(Domain, PI) :-
    member(Name, [achieves, deletes]),
    current_predicate(Domain:Name/2),
    Head =.. [Name, _, E],
    clause(Domain:Head, _),
    nonvar(E),
    pi_of(E, PI).

pi_of(T, N/A) :-
    functor(T, N, A).

%!  classify(+Ctx, +Condition, -Kind) is det.

classify(Ctx, C, Kind) :-
    ctx_domain(Ctx, Domain),
    ctx_kinds(Ctx, Kinds),
    (   var(C)
    ->  not_a_condition(Domain, C)
    ;   C = (_ \= _)
    ->  Kind = inequality
    ;   pi_of(C, PI),
        get_assoc(PI, Kinds, Kind0)
    ->  Kind = Kind0
    ;   predicate_property(Domain:C, defined)
    ->  Kind = test
    ;   not_a_condition(Domain, C)
    ).

not_a_condition(Domain, C) :-
    format(string(Why), "not a fluent, derived or static relation, or test of domain ~w",
           [Domain]),
    throw(error(domain_error(fluent, C), context(_, Why))).


index_atoms(Atoms, Index) :-
    empty_assoc(E),
    foldl(index_atom, Atoms, E, Index).

index_atom(Atom, I0, I) :-
    pi_of(Atom, PI),
    (   get_assoc(PI, I0, As)
    ->  put_assoc(PI, I0, [Atom|As], I)
    ;   put_assoc(PI, I0, [Atom], I)
    ).

start_atom(Ctx, P, Atom) :-
    ctx_start(Ctx, Start),
    pi_of(P, PI),
    get_assoc(PI, Start, Atoms),
    member(Atom, Atoms).

                 /*******************************
                 *      STATIC RELATIONS        *
                 *******************************/

%!  condition_solutions(+Ctx, +Kind, +Goal, -Count, -Solutions) is det.
%
%   All instances of the static relation or test Goal, or Count = inf if
%   Goal is a test not instantiated enough to run.  Static relations are
%   memoised by variant in the context's trie.

condition_solutions(Ctx, static, Goal, Count, Sols) :-
    static_solutions(Ctx, Goal, Sols),
    length(Sols, Count).
condition_solutions(Ctx, test, Goal, Count, Sols) :-
    ctx_domain(Ctx, Domain),
    (   catch(findall(Goal, Domain:Goal, Sols), error(instantiation_error, _), fail)
    ->  length(Sols, Count)
    ;   Count = inf,
        Sols = []
    ).

static_solutions(Ctx, Goal, Sols) :-
    ctx_memo(Ctx, Memo),
    (   trie_lookup(Memo, Goal, Sols0)
    ->  Sols = Sols0
    ;   findall(Goal, prove_static(Ctx, Goal), Sols),
        trie_insert(Memo, Goal, Sols)
    ).

prove_static(Ctx, Goal) :-
    ctx_domain(Ctx, Domain),
    ctx_rules(Ctx, Rules),
    (   Rules = rules(Id),
        \+ \+ static_head(Id, Goal)
    ->  static_rule(Id, Ctx, Goal)
    ;   current_predicate(Domain:(<<)/2),
        \+ \+ clause(Domain:(Goal << _), _)
    ->  Domain:(Goal << Body),
        prove_body(Ctx, Body)
    ;   Domain:Goal
    ).

%   A proof of a static relation runs through the conjuncts of its
%   rules, each of them classified (prove_body/2) again and again: the
%   soccer domain's rules enumerate the waypoints, and the look-ups and
%   meta-calls cost more than the proof.  Rules is rules(Id): the `<<`
%   clauses of some predicates are compiled, all of a predicate's in
%   clause order, into clauses `static_rule(Id, Ctx, Head) :- Body`,
%   with static_head(Id, Head) facts, each conjunct of Body classified
%   once, as prove_body/2 would: `X \= Y` itself, a static relation as
%   static_goal/2 (memoised in Ctx), any other goal called in Domain
%   (through call/1 when it is a control construct, so that a cut in it
%   stays local, as in prove_body/2's meta-call).  A goal no compiled
%   head matches is proved as before: a predicate is compiled whole, so
%   none of its `<<` clauses matches it either.  Only predicates with a
%   rule whose body is more than `true` are compiled (a PDDL domain's
%   thousands of facts are proved as well by calling them), and none
%   with a conjunct unbound in the clause (known only once it runs).
static_rules(Domain, Kinds, Rules) :-
    (   current_predicate(Domain:(<<)/2)
    ->  findall(PI, ( clause(Domain:(H << B), true),
                      B \== true,
                      nonvar(H),
                      pi_of(H, PI)
                    ),
                PIs0),
        sort(PIs0, PIs1),
        include(compilable_static(Domain), PIs1, PIs)
    ;   PIs = []
    ),
    (   PIs == []
    ->  Rules = none
    ;   flag(pop_static_rules, Id, Id + 1),
        forall(( member(N/A, PIs),
                 functor(H, N, A),
                 clause(Domain:(H << B), true)
               ),
               (   body_goals(B, Domain, Kinds, Ctx, Goals),
                   list_conjunction(Goals, Body),
                   assertz((static_rule(Id, Ctx, H) :- Body)),
                   assertz(static_head(Id, H))
               )),
        Rules = rules(Id)
    ).

compilable_static(Domain, N/A) :-
    functor(H, N, A),
    forall(clause(Domain:(H << B), true),
           bound_conjuncts(B)).

bound_conjuncts(B) :-
    (   var(B)
    ->  fail
    ;   B = (X, Y)
    ->  bound_conjuncts(X),
        bound_conjuncts(Y)
    ;   true
    ).

body_goals(true, _, _, _, []) :-
    !.
body_goals((A, B), Domain, Kinds, Ctx, Goals) :-
    !,
    body_goals(A, Domain, Kinds, Ctx, As),
    body_goals(B, Domain, Kinds, Ctx, Bs),
    append(As, Bs, Goals).
body_goals(Goal, Domain, Kinds, Ctx, [G]) :-
    (   Goal = (_ \= _)
    ->  G = Goal
    ;   pi_of(Goal, PI),
        get_assoc(PI, Kinds, static)
    ->  G = static_goal(Ctx, Goal)
    ;   control_goal(Goal)
    ->  G = call(Domain:Goal)
    ;   G = Domain:Goal
    ).

control_goal(!).
control_goal((_ ; _)).
control_goal((_ -> _)).
control_goal((_ *-> _)).
control_goal(\+ _).
control_goal(_ : _).

list_conjunction([], true).
list_conjunction([G], G) :-
    !.
list_conjunction([G|Gs], (G, Body)) :-
    list_conjunction(Gs, Body).

%   A static relation in a compiled rule's body.
static_goal(Ctx, Goal) :-
    static_solutions(Ctx, Goal, Sols),
    member(Goal, Sols).

prove_body(_, true) :-
    !.
prove_body(Ctx, (A, B)) :-
    !,
    prove_body(Ctx, A),
    prove_body(Ctx, B).
prove_body(Ctx, Goal) :-
    ctx_domain(Ctx, Domain),
    (   Goal = (_ \= _)
    ->  call(Goal)
    ;   pi_of(Goal, PI),
        ctx_kinds(Ctx, Kinds),
        get_assoc(PI, Kinds, static)
    ->  static_solutions(Ctx, Goal, Sols),
        member(Goal, Sols)
    ;   Domain:Goal
    ).

body_conditions(true, []) :-
    !.
body_conditions((A, B), Cs) :-
    !,
    body_conditions(A, As),
    body_conditions(B, Bs),
    append(As, Bs, Cs).
body_conditions(C, [C]).

                 /*******************************
                 *         HEURISTIC            *
                 *******************************/

%!  relaxed_costs(+Ctx, +Schemas, +State, -H) is det.
%
%   H = h(Costs, ByPI, Actions, Achievers): the h_add cost of every atom
%   reachable from State when deletes are ignored (Costs, a trie from
%   ground atom to cost) and, for each predicate, its atoms cheapest
%   first (ByPI, an assoc).  A generalised Dijkstra: an atom's cost is
%   final when it leaves the queue; an action instance is formed when
%   its last precondition becomes final, costs 1 + the sum of its
%   preconditions' costs, and offers that cost to its effects.  Costs,
%   the set of instances and the achiever counts do not depend on the
%   order in which atoms of equal cost leave the queue, nor does any
%   use of ByPI (each takes the least cost, or all atoms, of a pattern).
%
%   The maps the pass updates per atom and per instance are tries (one
%   C call per look-up or insertion, where an assoc costs a Prolog
%   descent and rebuild), and an atom joins the queue again only when
%   it is offered a lower cost than before.

relaxed_costs(Ctx, Schemas, State, h(Costs, ByPI, Actions, Achievers)) :-
    trie_new(Costs),
    trie_new(Best),
    trie_new(Done),
    trie_new(Achievers),
    % a ground precondition can be looked up by itself in Costs unless
    % some atom of the state has variables (it would unify, not match)
    (   ground(State)
    ->  Lookup = trie
    ;   Lookup = scan
    ),
    make_relax([ctx(Ctx), schemas(Schemas), costs(Costs), best(Best), done(Done),
                achievers(Achievers), lookup(Lookup)], R),
    empty_heap(Q0),
    foldl(offer_atom(R, 0), State, Q0, Q1),
    findall(I, free_instance(Ctx, Schemas, I), Free),
    offer_instances(Free, R, Q1, Q2, [], Instances0),
    dijkstra(R, Q2, [], Instances0, Final, Instances),
    final_by_pi(Final, ByPI),
    instance_index(Instances, Actions).

%   The action schemas for the call's kinds, as clauses under the
%   number Schemas: schema_free(Schemas, Action, Checks, Effects) for
%   each schema with no fluent precondition, and
%   schema_trigger(Schemas, Atom, Action, OtherFluents, Checks, Effects)
%   for each fluent precondition Atom of each schema, so that a newly
%   final atom wakes only the schemas it can take part in, by head
%   unification (a clause call, where a list of terms would need a copy
%   of each).  Effects (schema_effects/3) are what an instance adds.
%   Kept is true when the clauses stay for later calls, false when the
%   caller must forget them (a domain that is not cached).  Tests are
%   the test conditions the schemas were classified with: an entry is
%   only used while they are still defined.
domain_schemas(Ctx, Stamp, Extra, Schemas, Kept) :-
    ctx_domain(Ctx, Domain),
    (   schema_cache(Domain, Stamp, Extra, Tests, Schemas0),
        forall(member(T, Tests), predicate_property(Domain:T, defined))
    ->  Schemas = Schemas0,
        Kept = true
    ;   findall(Schema, action_schema(Ctx, Schema), List),
        schema_tests(List, Tests),
        flag(pop_schemas, Schemas, Schemas + 1),
        assert_schemas(Domain, List, Schemas),
        (   domain_cache(Domain, Stamp, _, _)
        ->  forall(retract(schema_cache(Domain, _, Extra, _, Old)),
                   forget_schemas(Old)),
            schema_cache_size(Max),
            (   aggregate_all(count, schema_cache(Domain, _, _, _, _), N),
                N >= Max,
                retract(schema_cache(Domain, _, _, _, Oldest))
            ->  forget_schemas(Oldest)
            ;   true
            ),
            assertz(schema_cache(Domain, Stamp, Extra, Tests, Schemas)),
            Kept = true
        ;   Kept = false
        )
    ).

%   The most sets of schemas a thread keeps for one domain: one for each
%   set of state-only fluents it was called with (usually none).
schema_cache_size(8).

%   schema(Action, Fluents, Checks): one way to apply Action, its derived
%   preconditions expanded, split into fluents and the rest.
action_schema(Ctx, schema(A, Fluents, Checks)) :-
    ctx_domain(Ctx, Domain),
    catch(Domain:preconditions(A, Ps), error(instantiation_error, _), fail),
    expand_conditions(Ctx, Ps, Fluents, Checks).

expand_conditions(_, [], [], []).
expand_conditions(Ctx, [C|Cs], Fs, Ks) :-
    classify(Ctx, C, Kind),
    (   Kind == fluent
    ->  Fs = [C|Fs1],
        expand_conditions(Ctx, Cs, Fs1, Ks)
    ;   Kind == derived
    ->  ctx_domain(Ctx, Domain),
        Domain:(C <- Body),
        body_conditions(Body, Bs),
        append(Bs, Cs, Cs1),
        expand_conditions(Ctx, Cs1, Fs, Ks)
    ;   Ks = [Kind-C|Ks1],
        expand_conditions(Ctx, Cs, Fs, Ks1)
    ).

schema_tests(Schemas, Tests) :-
    findall(T, ( member(schema(_, _, Ks), Schemas),
                 member(test-C, Ks),
                 functor(C, N, A),
                 functor(T, N, A)
               ),
            Tests0),
    sort(Tests0, Tests).

assert_schemas(Domain, Schemas, Id) :-
    (   facts_only(Domain, achieves(_, _))
    ->  findall(A-E, clause(Domain:achieves(A, E), true), Achieves)
    ;   Achieves = rules
    ),
    forall(member(schema(A, Fs, Ks), Schemas),
           (   schema_effects(Achieves, A, Effects),
               (   Fs == []
               ->  assertz(schema_free(Id, A, Ks, Effects))
               ;   forall(nth1(_, Fs, F, Others),
                          assertz(schema_trigger(Id, F, A, Others, Ks, Effects)))
               )
           )).

%   Effects is effects(Es), Es the effects of Action in the order of
%   the achieves/2 facts (Achieves, as A-E pairs), sharing Action's
%   variables, so that an instance's effects are bound with it: what
%   calling achieves/2 on each instance would give, when every fact that
%   applies to some instance of Action applies to all of them (its
%   action subsumes Action).  Otherwise, or when achieves/2 has rules
%   (Achieves = rules), Effects is `call`: ask achieves/2 per instance.
schema_effects(rules, _, call).
schema_effects(Achieves, A, Effects) :-
    Achieves \== rules,
    (   schema_effect_list(Achieves, A, Es)
    ->  Effects = effects(Es)
    ;   Effects = call
    ).

schema_effect_list([], _, []).
schema_effect_list([A1-E1|Achieves], A, Es) :-
    (   \+ A1 \= A
    ->  subsumes_term(A1, A),
        copy_term(A1-E1, A-E),
        Es = [E|Es1]
    ;   Es = Es1
    ),
    schema_effect_list(Achieves, A, Es1).

%   R is the relaxed pass's record (relax_ctx/2 and friends): the
%   context, the schemas' number, Costs, Achievers and the Lookup
%   mode as in relaxed_costs/4, Best the least cost each atom was
%   offered, Done the ground instances formed with their least cost so
%   far.  Final collects the atoms as they
%   become final, Atom-Cost, the last first.

:- record relax(ctx, schemas, costs, best, done, achievers, lookup).

dijkstra(R, Q0, Final0, Is0, Final, Is) :-
    (   get_from_heap(Q0, C, Atom, Q1)
    ->  relax_costs(R, Costs),
        (   trie_lookup(Costs, Atom, _)
        ->  dijkstra(R, Q1, Final0, Is0, Final, Is)
        ;   trie_insert(Costs, Atom, C),
            findall(I, woken_instance(R, Atom, C, I), Woken),
            offer_instances(Woken, R, Q1, Q2, Is0, Is1),
            dijkstra(R, Q2, [Atom-C|Final0], Is1, Final, Is)
        )
    ;   Final = Final0,
        Is = Is0
    ).

%   ByPI: predicate -> its final atoms, cheapest first.
final_by_pi(Final, ByPI) :-
    reverse(Final, InOrder),
    keyed_by_pi(InOrder, Keyed),
    keysort(Keyed, Sorted),
    group_pairs_by_key(Sorted, Groups),
    list_to_assoc(Groups, ByPI).

keyed_by_pi([], []).
keyed_by_pi([Atom-C|Final], [PI-(Atom-C)|Keyed]) :-
    pi_of(Atom, PI),
    keyed_by_pi(Final, Keyed).

%   The final atom Atom, of cost C, is precondition Atom of trigger T,
%   and the other preconditions are final atoms too: looked up in Costs
%   when ground, else enumerated from it (trie_gen/3 follows the bound
%   part of the pattern, not every atom of the predicate).
woken_instance(R, Atom, C, i(A, Cost, Effects)) :-
    relax_schemas(R, Schemas),
    schema_trigger(Schemas, Atom, A, Others, Ks, Effects),
    relax_costs(R, Costs),
    relax_lookup(R, Lookup),
    final_preconditions(Others, Costs, Lookup, C, Sum),
    relax_ctx(R, Ctx),
    relaxed_checks(Ks, Ctx),
    ground(A),
    (   ctx_costs(Ctx, true)
    ->  action_cost(Ctx, A, AC),
        Cost is Sum + AC
    ;   Cost is Sum + 1
    ).

final_preconditions([], _, _, S, S).
final_preconditions([F|Fs], Costs, Lookup, S0, S) :-
    (   Lookup == trie,
        ground(F)
    ->  trie_lookup(Costs, F, C)
    ;   trie_gen(Costs, F, C)
    ),
    S1 is S0 + C,
    final_preconditions(Fs, Costs, Lookup, S1, S).

%   In the relaxation a check that cannot be decided yet is assumed true.
relaxed_checks([], _).
relaxed_checks([Kind-C|Ks], Ctx) :-
    relaxed_check(Kind, Ctx, C),
    relaxed_checks(Ks, Ctx).

relaxed_check(inequality, _, X \= Y) :-
    X \== Y.
relaxed_check(static, Ctx, C) :-
    static_solutions(Ctx, C, Sols),
    member(C, Sols).
relaxed_check(test, Ctx, C) :-
    condition_solutions(Ctx, test, C, Count, Sols),
    (   Count == inf
    ->  true
    ;   member(C, Sols)
    ).

%   An instance of a schema without fluent preconditions: it costs its
%   action cost, 1 by default.
free_instance(Ctx, Schemas, i(A, Cost, Effects)) :-
    schema_free(Schemas, A, Ks, Effects),
    relaxed_checks(Ks, Ctx),
    action_cost(Ctx, A, Cost).

offer_instances([], _, Q, Q, Is, Is).
offer_instances([i(A, Cost, Effects)|Woken], R, Q0, Q, Is0, Is) :-
    offer_instance(R, Cost, A, Effects, Q0, Q1, Is0, Is1),
    offer_instances(Woken, R, Q1, Q, Is1, Is).

%   A new instance A of cost Cost joins the instances (Is), counts as
%   an achiever of its ground effects and offers them Cost.  An instance
%   formed again (from another schema, or with other atoms for a
%   precondition variable that is no argument of the action) costs the
%   least of its derivations, h_add's cost: a cheaper one offers its
%   effects the lower cost (they cannot be final yet, as every instance
%   costs more than the atom whose turn formed it).  Only an action
%   without fluent preconditions can be formed with variables, at cost
%   1; such instances are told apart by identity (==).
offer_instance(R, Cost, A, Effects, Q0, Q, Is0, Is) :-
    (   ground(A)
    ->  relax_done(R, Done),
        (   trie_lookup(Done, A, Cost0)
        ->  Is = Is0,
            (   Cost < Cost0
            ->  trie_update(Done, A, Cost),
                instance_effects(Effects, R, A, Es),
                offer_effects(Es, R, Cost, none, Q0, Q)
            ;   Q = Q0
            )
        ;   trie_insert(Done, A, Cost),
            new_instance(R, Cost, A, Effects, Q0, Q),
            Is = [A|Is0]
        )
    ;   \+ ( member(I, Is0),
             I == A
           )
    ->  new_instance(R, Cost, A, Effects, Q0, Q),
        Is = [A|Is0]
    ;   Q = Q0,
        Is = Is0
    ).

new_instance(R, Cost, A, Effects, Q0, Q) :-
    instance_effects(Effects, R, A, Es),
    relax_achievers(R, Achievers),
    offer_effects(Es, R, Cost, Achievers, Q0, Q).

%   The ground effects of instance A.
instance_effects(effects(Es0), _, _, Es) :-
    ground_terms(Es0, Es).
instance_effects(call, R, A, Es) :-
    relax_ctx(R, Ctx),
    ctx_domain(Ctx, Domain),
    findall(E, ground_effect(Domain, A, E), Es).

ground_effect(Domain, A, E) :-
    Domain:achieves(A, E),
    ground(E).

ground_terms([], []).
ground_terms([T|Ts], Gs) :-
    (   ground(T)
    ->  Gs = [T|Gs1]
    ;   Gs = Gs1
    ),
    ground_terms(Ts, Gs1).

%   Offer Cost to each effect and, unless Achievers is `none` (an
%   instance seen before), count the instance as an achiever of each.
offer_effects([], _, _, _, Q, Q).
offer_effects([E|Es], R, Cost, Achievers, Q0, Q) :-
    (   Achievers == none
    ->  true
    ;   trie_lookup(Achievers, E, N0)
    ->  N is N0 + 1,
        trie_update(Achievers, E, N)
    ;   trie_insert(Achievers, E, 1)
    ),
    offer_atom(R, Cost, E, Q0, Q1),
    offer_effects(Es, R, Cost, Achievers, Q1, Q).

%   Atom joins the queue unless it was offered as cheaply before (which
%   includes every atom already final).
offer_atom(R, Cost, Atom, Q0, Q) :-
    relax_best(R, Best),
    (   trie_lookup(Best, Atom, B),
        B =< Cost
    ->  Q = Q0
    ;   trie_update(Best, Atom, Cost),
        add_to_heap(Q0, Cost, Atom, Q)
    ).

%   Actions: the instances by predicate, each list ordered and with its
%   length, so a step is matched against the fewest candidates
%   (instance_candidates/3).  The standard order sorts terms by arity
%   and name first, so the instances of a predicate are consecutive.
instance_index(Instances, Actions) :-
    msort(Instances, Sorted),
    pi_runs(Sorted, Pairs0),
    keysort(Pairs0, Pairs),
    list_to_assoc(Pairs, Actions).

pi_runs([], []).
pi_runs([A|As], [PI-(Len-[A|Run])|Runs]) :-
    pi_of(A, PI),
    same_pi_run(As, PI, Run, Rest),
    length([A|Run], Len),
    pi_runs(Rest, Runs).

same_pi_run([], _, [], []).
same_pi_run([A|As], PI, Run, Rest) :-
    (   pi_of(A, PI)
    ->  Run = [A|Run1],
        same_pi_run(As, PI, Run1, Rest)
    ;   Run = [],
        Rest = [A|As]
    ).

%   The candidate instances for A: the shortest among the instances of
%   its predicate and, for each ground argument, those with the same
%   value there (none if some argument matches no instance).
instance_candidates(Ctx, A, Candidates) :-
    ctx_relaxed(Ctx, h(_, _, Actions, _)),
    pi_of(A, PI),
    get_assoc(PI, Actions, Len0-All),
    PI = _/Arity,
    shortest_candidates(1, Arity, Ctx, A, PI, All, Len0-All, Candidates).

shortest_candidates(I, Arity, Ctx, A, PI, All, Len0-C0, Candidates) :-
    (   I > Arity
    ->  Candidates = C0
    ;   I1 is I + 1,
        arg(I, A, V),
        (   ground(V)
        ->  position_instances(Ctx, PI, I, V, All, Len1-C1),
            (   Len1 < Len0
            ->  Best = Len1-C1
            ;   Best = Len0-C0
            )
        ;   Best = Len0-C0
        ),
        shortest_candidates(I1, Arity, Ctx, A, PI, All, Best, Candidates)
    ).

%   Len-Instances, the instances of PI (All) with V as argument I, in
%   order.  Only the keys a search asks about are made, each once per
%   call, memoised in the context's trie (under a key no domain goal
%   has): a search asks about a few of them, where an index of all
%   would hold every value of every argument.
position_instances(Ctx, PI, I, V, All, Entry) :-
    ctx_memo(Ctx, Memo),
    Key = '$pop_position_instances'(PI, I, V),
    (   trie_lookup(Memo, Key, Entry0)
    ->  Entry = Entry0
    ;   with_argument(All, I, V, As),
        length(As, Len),
        Entry = Len-As,
        trie_insert(Memo, Key, Entry)
    ).

with_argument([], _, _, []).
with_argument([A|As], I, V, With) :-
    arg(I, A, V1),
    (   V1 == V
    ->  With = [A|With1]
    ;   With = With1
    ),
    with_argument(As, I, V, With1).

%!  fluent_cost(+Ctx, +P, -Cost) is det.
%
%   h_add cost of the open condition P; inf when no reachable atom
%   unifies with it.

fluent_cost(Ctx, P, Cost) :-
    ctx_relaxed(Ctx, h(Costs, ByPI, _, _)),
    (   ground(P)
    ->  (   trie_lookup(Costs, P, Cost0)
        ->  Cost = Cost0
        ;   Cost = inf
        )
    ;   pi_of(P, PI),
        get_assoc(PI, ByPI, L),
        member(A-C, L),
        \+ A \= P
    ->  Cost = C
    ;   Cost = inf
    ).

%!  plan_h(+Ctx, +Heuristic, +Node, -H) is semidet.
%
%   The estimate of Heuristic (`add`, `addr` or `ff`, see the module
%   header) of Plan's open conditions; fails if one of
%   them cannot be reached.  The conditions of a step whose action still
%   has variables are costed together, as the cheapest of the step's
%   reachable ground instances: a lifted condition alone (`clear(X)`)
%   would cost as little as its cheapest instance anywhere, and a plan
%   of lifted steps would look almost done.  A lifted step with no
%   reachable instance fails the plan.  Node is node(Plan, _, Effects,
%   Waiting, Key), as a search node holds it (the plan's effect index,
%   the number of its open conditions that are not fluents and its key,
%   which may be unbound).

plan_h(Ctx, Heur, node(Plan, _, Effects, W, Key), H) :-
    Plan = plan(As, Ord, _, Agenda0, _),
    (   ( Heur == addr ; Heur == add ),
        W == 0,
        nonvar(Ord),
        Ord = ord(Succ, _),
        nonvar(Effects),
        Effects = effects(eff(Map, Lifted), _),
        Lifted == [],
        (   nonvar(Key),
            Key = keys(_, _, _, _)
        ->  true                    % a plan with a digit key is ground
        ;   ground(As)
        )
    ->  ctx_relaxed(Ctx, h(Costs, _, _, _)),
        ground_fluents_h(Agenda0, Heur, Ctx, Costs, Map, Succ, 0, H)
    ;   any_plan_h(Ctx, Heur, Plan, Effects, W, H)
    ).

any_plan_h(Ctx, Heur, Plan, Effects, W, H) :-
    Plan = plan(As, _, _, Agenda0, _),
    (   Heur == add
    ->  Agenda = Agenda0
    ;   effects_index(achieves, Effects, Plan, Adders),
        exclude(reusable(Ctx, W, Adders), Agenda0, Agenda)
    ),
    (   ground(As)
    ->  H1 = 0,
        Direct = Agenda
    ;   foldl(step_goals_cost(Ctx, Agenda), As, 0, H1),
        include(goal_of_ground_step(As), Agenda, Direct)
    ),
    (   Heur == ff
    ->  relaxed_plan_cost(Ctx, W, Direct, H2)
    ;   goals_cost(Ctx, W, Direct, H2)
    ),
    H is H1 + H2.

%   h_add (Heur `add`) or ADDR (`addr`) of a plan of ground steps,
%   every open condition a fluent (W = 0), Map the ground adds index of
%   its steps (plan_effects/3) with no lifted step, Succ the successor
%   sets: the sum, in agenda order, of the h_add costs (fluent_cost/3,
%   from the trie Costs) of the conditions, with ADDR only those no
%   step supplies (reusable/4), in one pass; a condition with variables
%   is costed as plan_h/4's general case does.
ground_fluents_h([], _, _, _, _, _, H, H).
ground_fluents_h([goal(P, N)|Gs], Heur, Ctx, Costs, Map, Succ, H0, H) :-
    (   ground(P)
    ->  (   Heur == addr,
            memberchk(P-Bits, Map),
            (   integer(N)
            ->  arg(N, Succ, S),
                Bits /\ \ (S \/ (1 << N)) =\= 0
            ;   true
            )
        ->  H1 = H0
        ;   trie_lookup(Costs, P, C),
            H1 is H0 + C
        )
    ;   Index = index(achieves, Map, [], ord(Succ, _)),
        (   Heur == addr,
            reusable(Ctx, 0, Index, goal(P, N))
        ->  H1 = H0
        ;   goal_cost(Ctx, 0, goal(P, N), H0, H1)
        )
    ),
    ground_fluents_h(Gs, Heur, Ctx, Costs, Map, Succ, H1, H).

%   hFF (Hoffmann & Nebel's FF heuristic, over a partial plan's open
%   conditions as in RePOP): the cost of a relaxed plan that achieves
%   the ground open fluents Goals from State, each atom by its best
%   supporter (supporter/4), an action counted once however many atoms
%   it serves; an open condition that a step of the plan can supply was
%   left out by the caller (reuse), an atom of State costs nothing.  A
%   lifted condition costs its h_add.  Fails when a goal is unreachable.
relaxed_plan_cost(Ctx, W, Goals, H) :-
    foldl(relaxed_goal(Ctx, W), Goals, rp([], [], 0), rp(_, Actions, H0)),
    foldl(step_cost_of(Ctx), Actions, H0, H).

relaxed_goal(Ctx, W, goal(P, _), RP0, RP) :-
    agenda_kind(Ctx, W, P, Kind),
    (   Kind \== fluent
    ->  RP = RP0
    ;   ground(P)
    ->  relaxed_atom(Ctx, P, RP0, RP)
    ;   fluent_cost(Ctx, P, C),
        C \== inf,
        RP0 = rp(Seen, Actions, H0),
        H is H0 + C,
        RP = rp(Seen, Actions, H)
    ).

relaxed_atom(Ctx, P, RP0, RP) :-
    RP0 = rp(Seen, Actions, H),
    (   memberchk(P, Seen)
    ->  RP = RP0
    ;   \+ \+ start_atom(Ctx, P, P)
    ->  RP = rp([P|Seen], Actions, H)
    ;   supporter(Ctx, P, A, Pres),
        (   memberchk(A, Actions)
        ->  RP1 = rp([P|Seen], Actions, H)
        ;   RP1 = rp([P|Seen], [A|Actions], H)
        ),
        foldl(relaxed_precondition(Ctx), Pres, RP1, RP)
    ).

relaxed_precondition(Ctx, P, RP0, RP) :-
    (   ground(P)
    ->  relaxed_atom(Ctx, P, RP0, RP)
    ;   RP = RP0
    ).

step_cost_of(Ctx, A, H0, H) :-
    action_cost(Ctx, A, C),
    H is H0 + C.

%   A supports the ground atom P in the relaxation: a reachable ground
%   instance adding P whose cost (its action cost plus its fluent
%   preconditions' h_add) is least, Pres those preconditions.  Memoised
%   in the context's trie; fails when P is unreachable.
supporter(Ctx, P, A, Pres) :-
    ctx_memo(Ctx, Memo),
    Key = '$pop_supporter'(P),
    (   trie_lookup(Memo, Key, Found0)
    ->  Found = Found0
    ;   ctx_domain(Ctx, Domain),
        findall(C-s(A1, Fs), ( Domain:achieves(A1, P),
                               ground_instance(Ctx, A1),
                               Domain:preconditions(A1, Ps),
                               expand_conditions(Ctx, Ps, Fs, _),
                               foldl(fluent_cost_sum(Ctx), Fs, 0, C0),
                               action_cost(Ctx, A1, AC),
                               C is C0 + AC
                             ),
                Pairs),
        (   keysort(Pairs, [_-Best|_])
        ->  Found = Best
        ;   Found = none
        ),
        trie_insert(Memo, Key, Found)
    ),
    Found = s(A, Pres).

fluent_cost_sum(Ctx, P, H0, H) :-
    fluent_cost(Ctx, P, C),
    C \== inf,
    H is H0 + C.

%   ADDR: an open fluent condition that an existing step can supply
%   costs nothing.
reusable(Ctx, W, Adders, goal(P, N)) :-
    agenda_kind(Ctx, W, P, fluent),
    step_has(Ctx, Adders, N, P),
    !.

%   index(Relation, Map, Lifted, Os): a plan's steps by their effects of
%   Relation (`achieves` or `deletes`), for the many open conditions
%   and links asked about: Map the ground effects of its ground steps,
%   each as Atom-Steps, Steps the set of steps (a bitset as in the
%   orderings), the steps indexed last in front: an atom's first entry
%   has all of its steps, the entries behind it (a subset each) are
%   shadowed, so a step's effects go in front of a map it shares with
%   the index it came from; Lifted e(M, A) for each other step M of action A
%   (its action or an effect had variables when the step was indexed);
%   Os the plan's orderings.  A step that a later binding grounds stays
%   in Lifted, where has_effect/4 gives it the same effects.
%
%   A search node carries effects(Adds, Dels), each eff(Map, Lifted),
%   the index without the orderings: the search adds a step, never
%   removes one, so a child's effects are its parent's with the new
%   step's merged in (plan_step_effects/5), not rebuilt from the plan.
effects_index(achieves, effects(eff(Map, Lifted), _), plan(_, Os, _, _, _),
              index(achieves, Map, Lifted, Os)).
effects_index(deletes, effects(_, eff(Map, Lifted)), plan(_, Os, _, _, _),
              index(deletes, Map, Lifted, Os)).

%!  plan_effects(+Ctx, +Plan, -Effects) is det.
%
%   Effects is effects(Adds, Dels), the index of Plan's steps by what
%   they add and delete.

plan_effects(Ctx, plan(As, _, _, _, _), Effects) :-
    reverse(As, Oldest),
    foldl(step_effects(Ctx), Oldest, effects(eff([], []), eff([], [])), Effects).

%   Effects with the step K of Plan added.
plan_step_effects(Ctx, K, plan(As, _, _, _, _), Effects0, Effects) :-
    memberchk_step(K, As, A),
    step_effects(Ctx, act(K, A), Effects0, Effects).

step_effects(Ctx, act(M, A), effects(Adds0, Dels0), effects(Adds, Dels)) :-
    relation_step_effects(Ctx, achieves, M, A, Adds0, Adds),
    relation_step_effects(Ctx, deletes, M, A, Dels0, Dels).

relation_step_effects(Ctx, Relation, M, A, eff(Map0, Lifted0), eff(Map, Lifted)) :-
    (   ground(A),
        action_effects(Ctx, Relation, A, Es),
        ground(Es)
    ->  Bit is (1 << M),
        add_effects(Es, Bit, Map0, Map),
        Lifted = Lifted0
    ;   Map = Map0,
        Lifted = [e(M, A)|Lifted0]
    ).

%   Map is Map0 with the step Bit among the steps of each atom of Es, a
%   new first entry for each.
add_effects([], _, Map, Map).
add_effects([E|Es], Bit, Map0, Map) :-
    (   memberchk(E-B0, Map0)
    ->  B is B0 \/ Bit
    ;   B = Bit
    ),
    add_effects(Es, Bit, [E-B|Map0], Map).

%   Bits: the steps of the index with an effect that unifies with P.
effect_step_bits(Ctx, index(Relation, Map, Lifted, _), P, Bits) :-
    (   ground(P)
    ->  (   memberchk(P-B0, Map)
        ->  true
        ;   B0 = 0
        )
    ;   unifying_bits(Map, P, 0, B0)
    ),
    lifted_bits(Lifted, Ctx, Relation, P, B0, Bits).

unifying_bits([], _, Bits, Bits).
unifying_bits([E-B|Map], P, Bits0, Bits) :-
    (   \+ E \= P
    ->  Bits1 is Bits0 \/ B
    ;   Bits1 = Bits0
    ),
    unifying_bits(Map, P, Bits1, Bits).

lifted_bits([], _, _, _, Bits, Bits).
lifted_bits([e(M, A)|Lifted], Ctx, Relation, P, Bits0, Bits) :-
    (   has_effect(Ctx, Relation, A, P)
    ->  Bits1 is Bits0 \/ (1 << M)
    ;   Bits1 = Bits0
    ),
    lifted_bits(Lifted, Ctx, Relation, P, Bits1, Bits).

%   Mask: the steps that may come before N (all but N and its successors).
before_mask(N, ord(Succ, _), Mask) :-
    (   integer(N)
    ->  arg(N, Succ, S),
        Mask is \ (S \/ (1 << N))
    ;   Mask = -1
    ).

%   A step other than N, not necessarily after N, has an effect in the
%   index that unifies with P; nothing is bound.
step_has(Ctx, Index, N, P) :-
    effect_step_bits(Ctx, Index, P, Bits),
    Bits =\= 0,
    Index = index(_, _, _, Os),
    before_mask(N, Os, Mask),
    Bits /\ Mask =\= 0.

%   Count: the steps step_has/4 finds.
steps_having(Ctx, Index, N, P, Count) :-
    effect_step_bits(Ctx, Index, P, Bits),
    Index = index(_, _, _, Os),
    before_mask(N, Os, Mask),
    Count is popcount(Bits /\ Mask).

goal_of_ground_step(As, goal(_, N)) :-
    (   N == finish
    ->  true
    ;   memberchk(act(N, A), As),
        ground(A)
    ).

step_goals_cost(Ctx, Agenda, act(N, A), H0, H) :-
    (   ground(A)
    ->  H = H0
    ;   include(goal_of_step(N), Agenda, Goals),
        include(fluent_goal(Ctx), Goals, Fluents),
        lifted_step_cost(Ctx, A, Fluents, Cost),
        Cost = min(Min),
        H is H0 + Min
    ).

%   Cost is min(C), C the least cost of Fluents over A's reachable ground
%   instances, or `none` when no instance reaches them all.  It depends
%   only on the variant of A and Fluents, so it is memoised (under a key
%   no domain goal has) in the context's trie: many plans share a step.
lifted_step_cost(Ctx, A, Fluents, Cost) :-
    ctx_memo(Ctx, Memo),
    Key = '$pop_step_cost'(A, Fluents),
    (   trie_lookup(Memo, Key, Cost0)
    ->  Cost = Cost0
    ;   (   aggregate_all(min(C), ( ground_instance(Ctx, A),
                                    foldl(fluent_goal_cost(Ctx), Fluents, 0, C)
                                  ),
                          Min)
        ->  Cost = min(Min)
        ;   Cost = none
        ),
        trie_insert(Memo, Key, Cost)
    ).

fluent_goal(Ctx, goal(P, _)) :-
    classify(Ctx, P, fluent).

fluent_goal_cost(Ctx, goal(P, _), H0, H) :-
    fluent_cost(Ctx, P, C),
    C \== inf,
    H is H0 + C.

goal_of_step(N, goal(_, M)) :-
    M == N.

ground_instance(Ctx, A) :-
    instance_candidates(Ctx, A, Instances),
    member(A, Instances).

goals_cost(Ctx, W, Goals, H) :-
    foldl(goal_cost(Ctx, W), Goals, 0, H).

goal_cost(Ctx, W, goal(P, _), H0, H) :-
    agenda_kind(Ctx, W, P, Kind),
    (   Kind == fluent
    ->  fluent_cost(Ctx, P, C),
        C \== inf,
        H is H0 + C
    ;   H = H0
    ).

                 /*******************************
                 *           SEARCH             *
                 *******************************/

%   node(Plan, Threats, Effects, Waiting, Key): Threats the
%   threat(Step, Link) pairs found so far and not yet known to be
%   resolved, Effects Plan's steps indexed by their effects
%   (plan_effects/3), Waiting the number of Plan's open conditions that
%   are not fluents (static relations and tests waiting for bindings),
%   Key Plan's key in the set of plans seen (plan_key/3).  A
%   condition's kind is its predicate's, fixed for the call, so a
%   child's Waiting is its parent's, less the condition resolved or
%   proved, plus the new step's: with none waiting, no open condition
%   need be classified.

root_node(Ctx, Plan0, DB, node(Plan, Threats, Effects, W, Key)) :-
    Plan0 = plan(As, Os, Ls, Agenda0, DC0),
    check_constraints(DC0, DC1),
    normalise_agenda(Ctx, Agenda0, DC1, Agenda1, DC2),
    orderings_in(As, Os, Ord),
    waiting_count(Ctx, Agenda1, W0),
    propagate(Ctx, plan(As, Ord, Ls, Agenda1, DC2), W0, Plan, W),
    length(As, NA),
    NA =< DB,
    all_threats(Ctx, Plan, Threats),
    plan_effects(Ctx, Plan, Effects),
    plan_key(Ctx, Plan, Key).

%   W: the goals of Agenda that are not fluents.
waiting_count(Ctx, Agenda, W) :-
    aggregate_all(count, ( member(goal(C, _), Agenda),
                           \+ classify(Ctx, C, fluent)
                         ),
                  W).

%   The kind of C, an open condition of a plan with W of them not
%   fluents.
agenda_kind(Ctx, W, C, Kind) :-
    (   W == 0
    ->  Kind = fluent
    ;   classify(Ctx, C, Kind)
    ).

%   Re-classify an agenda given from outside: derived goals are expanded
%   and inequalities move to the constraints.
normalise_agenda(_, [], DC, [], DC).
normalise_agenda(Ctx, [goal(C, N)|Gs], DC0, Agenda, DC) :-
    add_conditions(Ctx, [C], N, Agenda1, _, DC0, DC1),
    normalise_agenda(Ctx, Gs, DC1, Agenda2, DC),
    append(Agenda1, Agenda2, Agenda).

%   A new plan joins the open list under p(F, T, Seq, H): F = g + W*h
%   (A*) or h (greedy), g the plan's cost (plan_cost/3), T the
%   tie-break (h, or the work: the open conditions and threats still to
%   resolve), and among equals the newest first (Seq is unique, so H,
%   the plan's h, never decides: it is kept for its children).  Parent
%   is parent(Plan, Waiting, H) of the node expanded, or `none`.
push_node(Ctx, Cfg, Seen, Parent, Node, Heap0-Seq0, Heap-Seq) :-
    Node = node(Plan, Threats, _, _, Key),
    cfg_heuristic(Cfg, Heur),
    (   trie_insert(Seen, Key),
        child_h(Ctx, Heur, Parent, Node, H)
    ->  plan_cost(Ctx, Plan, G),
        cfg_search(Cfg, Search),
        (   Search == astar
        ->  cfg_weight(Cfg, W),
            F is G + W*H
        ;   F = H
        ),
        cfg_tie_break(Cfg, TieBreak),
        (   TieBreak == h
        ->  T = H
        ;   Plan = plan(_, _, _, Agenda, _),
            length(Agenda, NA),
            length(Threats, NT),
            T is NA + NT
        ),
        Seq is Seq0 + 1,
        Tie is -Seq,
        add_to_heap(Heap0, p(F, T, Tie, H), Node, Heap)
    ;   Heap = Heap0,
        Seq = Seq0
    ).

%   H: the estimate of Heur for the plan of Node, a child of Parent.
%   h_add depends only on a plan's steps, its open conditions and how
%   many of them wait: a child that shares the very terms of its
%   parent's steps and agenda (a threat resolved in a ground plan, which
%   adds orderings only, expand/5) and has as many waiting has its
%   parent's h_add.  ADDR and hFF leave out what a step may supply,
%   which depends on the orderings too.
child_h(Ctx, Heur, Parent, Node, H) :-
    (   Heur == add,
        Parent = parent(plan(As0, _, _, Agenda0, _), W0, H0),
        Node = node(plan(As, _, _, Agenda, _), _, _, W, _),
        same_term(As, As0),
        same_term(Agenda, Agenda0),
        W == W0
    ->  H = H0
    ;   plan_h(Ctx, Heur, Node, H)
    ).

%   g: the number of steps, or the sum of their action costs when the
%   domain defines action_cost/2.
plan_cost(Ctx, plan(As, _, _, _, _), G) :-
    (   ctx_costs(Ctx, true)
    ->  foldl(step_cost(Ctx), As, 0, G)
    ;   length(As, G)
    ).

step_cost(Ctx, act(_, A), G0, G) :-
    action_cost(Ctx, A, C),
    G is G0 + C.

%!  action_cost(+Ctx, +Action, -Cost) is det.
%
%   The domain's action_cost/2 for Action (the least when it has
%   several answers), 1 when it defines none or has no answer (an
%   action with variables the cost depends on counts as the least of
%   its instances: 0 if the domain says nothing more).
%
%   @error type_error(nonneg_number, C) for a cost that is no number
%   >= 0.

action_cost(Ctx, A, Cost) :-
    (   ctx_costs(Ctx, true)
    ->  ctx_domain(Ctx, Domain),
        (   aggregate_all(min(C), Domain:action_cost(A, C), Min)
        ->  (   number(Min),
                Min >= 0
            ->  Cost = Min
            ;   type_error(nonneg_number, Min)
            )
        ;   Cost = 1
        )
    ;   Cost = 1
    ).

                 /*******************************
                 *        DUPLICATE KEYS        *
                 *******************************/

%   A plan's key in the set of plans seen.  Two plans have equal keys
%   exactly when they are variants of each other, leaving out the
%   predecessor sets (the successor sets determine them): the same
%   steps, links, agenda and constraints, as lists, and orderings.
%
%   A ground plan without constraints (every plan of a ground task once
%   its steps are grounded) has an exact key, not a hash:
%   keys(AsDigits, LsDigits, AgendaDigits, Succ).  Each list is one
%   integer whose digits, from the lowest, are its elements from the
%   head, every digit of a fixed width and never 0 (plan_digit/4: step
%   indices, and numbers for the terms, term_number/3 numbering each
%   distinct ground action or fluent of the call from 1), so an integer
%   is the digits of exactly one list: equal keys are equal plans, no
%   collision to check.  A child's key is its parent's edited where the
%   refinement changed the plan (edited_key/8): a new step, link or
%   goal goes in front, a shift and an or; the resolved goal is cut out
%   at its digit.  What it costs does not grow with the plan, where
%   hashing the plan's term does.
%
%   Any other plan (with variables or constraints, or a step index or a
%   term number too large for its field) is keyed by the SHA1 of its
%   variant (variant_sha1/2), as exact as SHA1.  Groundness is the same
%   for variants, and a digit key is a function of the plan, so the two
%   kinds of key never stand for the same plan.

plan_key(Ctx, Plan, Key) :-
    (   digit_key(Ctx, Plan, Key0)
    ->  Key = Key0
    ;   Plan = plan(As, ord(Succ, _), Ls, Agenda, DC),
        variant_sha1(key(As, Succ, Ls, Agenda, DC), Key)
    ).

digit_key(Ctx, Plan, keys(HAs, HLs, HAg, Succ)) :-
    Plan = plan(As, ord(Succ, _), Ls, Agenda, []),
    ground(Plan),
    list_digits(As, Ctx, step, 0, HAs),
    list_digits(Ls, Ctx, link, 0, HLs),
    list_digits(Agenda, Ctx, goal, 0, HAg).

%   H: the digits of the elements of Kind of List in front of (below)
%   the digits H0, the list's head lowest.
list_digits([], _, _, H, H).
list_digits([E|Es], Ctx, Kind, H0, H) :-
    list_digits(Es, Ctx, Kind, H0, H1),
    plan_digit(Ctx, Kind, E, D),
    digit_width(Kind, Width),
    H is D \/ (H1 << Width).

%   Key: the key of Plan, the child of a ground parent with key Key0
%   through Flaw, which put NewAs, NewLs and NewAgenda in front of the
%   parent's lists (child_delta/5); fails unless the parent has a digit
%   key and the child is ground without constraints (the parent's part
%   is ground, so the new elements tell).
edited_key(Ctx, Key0, Flaw, NewAs, NewLs, NewAgenda, Plan, keys(HAs, HLs, HAg, Succ)) :-
    Key0 = keys(HAs0, HLs0, HAg0, _),
    Plan = plan(_, ord(Succ, _), _, _, []),
    ground(NewAs-NewLs-NewAgenda),
    list_digits(NewAs, Ctx, step, HAs0, HAs),
    list_digits(NewLs, Ctx, link, HLs0, HLs),
    (   Flaw = goal(_, _, _, I)
    ->  digit_width(goal, GW),
        cut_digit(HAg0, GW, I, HAg1)
    ;   HAg1 = HAg0
    ),
    list_digits(NewAgenda, Ctx, goal, HAg1, HAg).

%   H: H0 without its I-th digit (of Width bits) from the lowest.
cut_digit(H0, Width, I, H) :-
    LowBits is Width*(I - 1),
    H is (H0 /\ ((1 << LowBits) - 1)) \/ ((H0 >> (LowBits + Width)) << LowBits).

%   A digit: step indices (`start` and `finish` are 0) in the low
%   fields of index_bits/1 each, a term's number above them: a step its
%   index, a goal its step's, a link both ends'.  A width is
%   number_bits/1 plus index_bits/1 per index.
digit_width(step, 48).
digit_width(goal, 48).
digit_width(link, 68).

%   Step indices below 2^20, a million steps; distinct ground actions
%   and fluents of one call below 2^28.
index_bits(20).
number_bits(28).

plan_digit(Ctx, step, act(K, A), D) :-
    index_field(step, K, KD),
    number_field(Ctx, A, N),
    index_bits(IB),
    D is (N << IB) \/ KD.
plan_digit(Ctx, link, cl(From, P, To), D) :-
    index_field(step, From, FD),
    index_field(finish, To, TD),
    number_field(Ctx, P, N),
    index_bits(IB),
    D is (((N << IB) \/ FD) << IB) \/ TD.
plan_digit(Ctx, goal, goal(C, M), D) :-
    index_field(finish, M, MD),
    number_field(Ctx, C, N),
    index_bits(IB),
    D is (N << IB) \/ MD.

%   KD: the field of step K where Pseudo, `step` for a producer
%   (`start` or a step) or `finish` for a consumer (a step or `finish`),
%   is the pseudo-step that field may hold as 0.
index_field(Pseudo, K, KD) :-
    (   integer(K)
    ->  index_bits(IB),
        K > 0,
        K < (1 << IB),
        KD = K
    ;   Pseudo == step
    ->  K == start,
        KD = 0
    ;   K == finish,
        KD = 0
    ).

number_field(Ctx, T, N) :-
    term_number(Ctx, T, N),
    number_bits(NB),
    N < (1 << NB).

%!  term_number(+Ctx, +Term, -N) is det.
%
%   N numbers the ground Term among the terms numbered in this call,
%   from 1, one number for each distinct term (kept in the context's
%   trie, under keys no domain goal has).

term_number(Ctx, T, N) :-
    ctx_memo(Ctx, Memo),
    (   trie_lookup(Memo, '$pop_number'(T), N0)
    ->  N = N0
    ;   (   trie_lookup(Memo, '$pop_numbers', Last)
        ->  true
        ;   Last = 0
        ),
        N is Last + 1,
        trie_update(Memo, '$pop_numbers', N),
        trie_insert(Memo, '$pop_number'(T), N)
    ).

:- set_prolog_flag(optimise, false).

search(Heap0, Seq0, Ctx, Cfg, Limits, Seen, Counts0, Outcome) :-
    Limits = limits(DB, _, _, _),
    Counts0 = counts(Expanded0, Generated0),
    (   heap_size(Heap0, 0)
    ->  Empty = true
    ;   Empty = false
    ),
    (   search_stops(Empty, Heap0, Seq0, Limits, Counts0, Outcome0)
    ->  Outcome = Outcome0
    ;   get_from_heap(Heap0, p(_, _, _, H), Node, Heap1),
        Node = node(Plan, Threats0, Effects, W, Key),
        live_threats(Plan, Ctx, Threats0, Threats),
        Expanded is Expanded0 + 1,
        (   Threats == [],
            Plan = plan(_, _, _, [], _)
        ->  Plan = plan(As, Ord, Ls, Agenda, DC),
            orderings_out(Ord, Os),
            Outcome = found(plan(As, Os, Ls, Agenda, DC), counts(Expanded, Generated0))
        ;   expand(Ctx, DB, Cfg, node(Plan, Threats, Effects, W, Key), Children),
            length(Children, NC),
            Generated is Generated0 + NC,
            debug(cpop(search), 'expanded ~d: ~p, ~d children',
                  [Expanded, Plan, NC]),
            foldl(push_node(Ctx, Cfg, Seen, parent(Plan, W, H)), Children,
                  Heap1-Seq0, Heap2-Seq),
            search(Heap2, Seq, Ctx, Cfg, Limits, Seen,
                   counts(Expanded, Generated), Outcome)
        )
    ).

:- set_prolog_flag(optimise, true).

%   The search of a run stops here, with Outcome: its open list Open
%   is empty (Empty is true), or a limit of Limits is reached.
search_stops(Empty, Open, Seq, Limits, Counts, Outcome) :-
    Limits = limits(_, Deadline, MaxNodes, MaxGenerated),
    Counts = counts(Expanded, Generated),
    (   Empty == true
    ->  Outcome = none(exhausted, Counts)
    ;   MaxNodes \== inf,
        Expanded >= MaxNodes
    ->  Outcome = paused(Open, Seq, Counts)
    ;   MaxGenerated \== inf,
        Generated >= MaxGenerated
    ->  Outcome = paused(Open, Seq, Counts)
    ;   Deadline \== inf,
        get_time(Now),
        Now > Deadline
    ->  Outcome = none(time_limit, Counts)
    ).

live_threats(Plan, Ctx, Threats0, Threats) :-
    include(is_threat(Ctx, Plan), Threats0, Threats).

                 /*******************************
                 *         REFINEMENT           *
                 *******************************/

%!  refine(+Ctx, +DB, +Cfg, +Node, -Child) is nondet.
%
%   Child resolves one flaw of Node, the one the strategy Cfg chooses
%   (choose_flaw/4), with at most DB steps.

refine(Ctx, DB, Cfg, Node, Child) :-
    choose_flaw(Cfg, Ctx, Node, Flaw),
    flaw_child(Ctx, DB, Flaw, Node, Child).

%   Child: Node with Flaw resolved, its effect index and key worked out.
flaw_child(Ctx, DB, Flaw, Node, Child) :-
    resolve_flaw(Flaw, Ctx, DB, Node, Child0, Added),
    child_effects(Ctx, Node, Added, Child0, Child1),
    keyed_child(Ctx, Child1, Child).

%   Children: the children of Node, refine/5's solutions, in order.
%   They are collected by findall/3, which copies each; the child of a
%   ground parent shares most of it (the steps, links, agenda and threats
%   before the refinement's: resolve_goal/7 and resolve_threat/5 put
%   what they add in front, and nothing of a ground plan is bound), so
%   of such a child only what is new is copied (child_delta/5) and put
%   in front of the parent's parts again (delta_child/5).  A plan with a
%   digit key is ground (plan_key/3), and a ground plan has no open
%   condition waiting to be proved (a ground static relation or test is
%   proved at once), so propagate/5 removes none of the parent's.
expand(Ctx, DB, Cfg, Node, Children) :-
    choose_flaw(Cfg, Ctx, Node, Flaw),
    Node = node(_, _, _, W, Key),
    (   W == 0,
        Key = keys(_, _, _, _)
    ->  findall(Delta, ( resolve_flaw(Flaw, Ctx, DB, Node, Child, Added),
                         child_delta(Flaw, Node, Child, Added, Delta)
                       ),
                Deltas),
        maplist(delta_child(Ctx, Flaw, Node), Deltas, Children)
    ;   findall(Child, flaw_child(Ctx, DB, Flaw, Node, Child), Children)
    ).

keyed_child(Ctx, node(Plan, Threats, Effects, W, _), node(Plan, Threats, Effects, W, Key)) :-
    plan_key(Ctx, Plan, Key).

%   A child's effect index: its parent's, with the new step's merged in
%   when Added is its index (`none` when it added no step).
child_effects(Ctx, node(_, _, Effects0, _, _), Added, node(Plan, Threats, _, W, Key),
              node(Plan, Threats, Effects, W, Key)) :-
    (   Added == none
    ->  Effects = Effects0
    ;   plan_step_effects(Ctx, Added, Plan, Effects0, Effects)
    ).

%   Delta: what Child, of a ground parent, holds that its parent does
%   not: delta(As, Ls, Agenda, Threats, Ord, DC, W, Added) with As, Ls,
%   Agenda and Threats the elements in front of those it shares with
%   its parent (or with the flaw: the agenda without the goal resolved,
%   the threats without the one resolved).  A child whose lists do not
%   end in the shared ones (none does today) is kept whole, as
%   whole(Child).
child_delta(Flaw, node(plan(As0, _, Ls0, Agenda0, _), Threats0, _, _, _),
            node(plan(As, Ord, Ls, Agenda, DC), Threats, _, W, _), Added, Delta) :-
    flaw_shared(Flaw, Agenda0, Threats0, AgendaShared, ThreatsShared),
    (   shared_tail(As, As0, NewAs),
        shared_tail(Ls, Ls0, NewLs),
        shared_tail(Agenda, AgendaShared, NewAgenda),
        shared_tail(Threats, ThreatsShared, NewThreats)
    ->  Delta = delta(NewAs, NewLs, NewAgenda, NewThreats, Ord, DC, W, Added)
    ;   Delta = whole(node(plan(As, Ord, Ls, Agenda, DC), Threats, _, W, _), Added)
    ).

%   The agenda and threats a child of Flaw shares.
flaw_shared(threat(_, Threats), Agenda0, _, Agenda0, Threats).
flaw_shared(goal(_, _, Agenda, _), _, Threats0, Agenda, Threats0).

%   List is New in front of Shared, the very term (same_term/2).
shared_tail(List, Shared, New) :-
    (   same_term(List, Shared)
    ->  New = []
    ;   List = [X|Xs],
        New = [X|New1],
        shared_tail(Xs, Shared, New1)
    ).

delta_child(Ctx, Flaw, Node, Delta, Child) :-
    Node = node(plan(As0, _, Ls0, Agenda0, _), Threats0, _, _, Key0),
    (   Delta = delta(NewAs, NewLs, NewAgenda, NewThreats, Ord, DC, W, Added)
    ->  flaw_shared(Flaw, Agenda0, Threats0, AgendaShared, ThreatsShared),
        append(NewAs, As0, As),
        append(NewLs, Ls0, Ls),
        append(NewAgenda, AgendaShared, Agenda),
        append(NewThreats, ThreatsShared, Threats),
        Plan = plan(As, Ord, Ls, Agenda, DC),
        (   edited_key(Ctx, Key0, Flaw, NewAs, NewLs, NewAgenda, Plan, Key1)
        ->  Key = Key1
        ;   plan_key(Ctx, Plan, Key)
        ),
        Child0 = node(Plan, Threats, _, W, Key)
    ;   Delta = whole(Child1, Added),
        keyed_child(Ctx, Child1, Child0)
    ),
    child_effects(Ctx, Node, Added, Child0, Child).

%   Child is a node with Effects unbound (child_effects/5 fills it),
%   Added the index of the step the refinement added, or `none`.
resolve_flaw(threat(threat(S, Link), Threats), Ctx, _, node(Plan0, _, _, W0, _),
             node(Plan, Threats, _, W, _), none) :-
    resolve_threat(Ctx, S, Link, Plan0, Plan1),
    propagate(Ctx, Plan1, W0, Plan, W).
resolve_flaw(goal(Goal, Kind, Agenda1, _), Ctx, DB, node(Plan0, Threats0, Effects0, W0, _),
             node(Plan, Threats, _, W, _), Added) :-
    Plan0 = plan(As, Os, Ls, _, DC),
    resolve_goal(Kind, Ctx, DB, Goal, plan(As, Os, Ls, Agenda1, DC), Plan1, New),
    (   Kind == fluent
    ->  W1 = W0
    ;   W1 is W0 - 1
    ),
    (   New = step(_, _, NewWaiting)
    ->  W2 is W1 + NewWaiting
    ;   W2 = W1
    ),
    propagate(Ctx, Plan1, W2, Plan, W),
    (   New = step(K, _, _)
    ->  Added = K
    ;   Added = none
    ),
    Effects0 = effects(_, Dels0),
    new_threats(Ctx, New, Plan, Dels0, Threats1),
    append(Threats1, Threats0, Threats).

%!  choose_flaw(+Cfg, +Ctx, +Node, -Flaw) is det.
%
%   The flaw the strategy works on: threat(Threat, OtherThreats) or
%   goal(Goal, Kind, OtherGoals, I), Goal the I-th of the agenda.  With `lcfr` and `zlifo` a threat
%   comes first (the first one found, or with threat_order(lr) the one
%   with the fewest resolutions), then an open condition as the flaw
%   order says.  With `lcfr_loc_conf` (VHPOP's LCFR-Loc-Conf,
%   {n,s,u}LR/{l}LR): among the threats and the unsafe open
%   conditions (a fluent that a step that may come before its step
%   deletes) the one with the fewest refinements, threats first among
%   equals; with none of them, the open condition of the newest step
%   (the local ones) with the fewest refinements.

choose_flaw(Cfg, Ctx, node(Plan, Threats, Effects, W, _), Flaw) :-
    cfg_flaw_order(Cfg, Order),
    (   Order == lcfr_loc_conf
    ->  conflict_first_flaw(Ctx, Plan, Threats, Effects, W, Flaw)
    ;   Threats = [T|Ts]
    ->  cfg_threat_order(Cfg, ThreatOrder),
        (   ThreatOrder == first
        ->  Flaw = threat(T, Ts)
        ;   threat_costs(Ctx, Plan, Threats, Costs),
            min_cost_index(Costs, I),
            nth1(I, Threats, Threat, Others),
            Flaw = threat(Threat, Others)
        )
    ;   Plan = plan(_, _, _, Agenda0, _),
        effects_index(achieves, Effects, Plan, Adders),
        select_flaw(Order, Ctx, W, Adders, Agenda0, I, Goal, Kind, Agenda),
        Flaw = goal(Goal, Kind, Agenda, I)
    ).

%   Cost-I for each threat: its number of resolutions.
threat_costs(Ctx, Plan, Threats, Costs) :-
    findall(Cost-I, ( nth1(I, Threats, threat(S, Link)),
                      aggregate_all(count, resolve_threat(Ctx, S, Link, Plan, _), Cost)
                    ),
            Costs).

conflict_first_flaw(Ctx, Plan, Threats, Effects, W, Flaw) :-
    Plan = plan(_, _, _, Agenda0, _),
    threat_costs(Ctx, Plan, Threats, TCosts),
    effects_index(achieves, Effects, Plan, Adders),
    effects_index(deletes, Effects, Plan, Deleters),
    findall(Cost-I, ( nth1(I, Agenda0, goal(C, N)),
                      agenda_kind(Ctx, W, C, fluent),
                      step_has(Ctx, Deleters, N, C),
                      flaw_cost(Ctx, W, Adders, C, N, Cost)
                    ),
            GCosts),
    (   TCosts == [],
        GCosts == []
    ->  newest_step_goals(Agenda0, Local),
        findall(Cost-I, ( member(I, Local),
                          nth1(I, Agenda0, goal(C, N)),
                          flaw_cost(Ctx, W, Adders, C, N, Cost)
                        ),
                LCosts),
        min_cost_index(LCosts, I),
        goal_flaw(Ctx, W, Agenda0, I, Flaw)
    ;   findall(Cost-t(I), member(Cost-I, TCosts), Ts),
        findall(Cost-g(I), member(Cost-I, GCosts), Gs),
        append(Ts, Gs, All),
        min_cost_index(All, Which),
        (   Which = t(I)
        ->  nth1(I, Threats, Threat, Others),
            Flaw = threat(Threat, Others)
        ;   Which = g(I),
            goal_flaw(Ctx, W, Agenda0, I, Flaw)
        )
    ).

goal_flaw(Ctx, W, Agenda0, I, goal(Goal, Kind, Agenda, I)) :-
    nth1(I, Agenda0, Goal, Agenda),
    Goal = goal(C, _),
    agenda_kind(Ctx, W, C, Kind).

%   The positions in the agenda of the goals of its newest step (the
%   largest index, finish when it holds only goals of finish).
newest_step_goals(Agenda, Positions) :-
    foldl([goal(_, N), M0, M]>>( integer(N),
                                 ( M0 == finish ; N > M0 )
                               -> M = N
                               ;  M = M0
                               ),
          Agenda, finish, Newest),
    findall(I, ( nth1(I, Agenda, goal(_, N)),
                 N == Newest
               ),
            Positions).

select_flaw(Flaw, Ctx, W, Adders, Agenda0, I, Goal, Kind, Agenda) :-
    (   W == 0,
        Adders = index(_, _, Lifted, _),
        Lifted == []
    ->  fluent_flaw_costs(Agenda0, 1, Ctx, Adders, Costs)
    ;   findall(Cost-I, ( nth1(I, Agenda0, goal(C, N)),
                          flaw_cost(Ctx, W, Adders, C, N, Cost)
                        ),
                Costs)
    ),
    flaw_index(Flaw, Costs, Agenda0, I),
    nth1(I, Agenda0, Goal, Agenda),
    Goal = goal(C, _),
    agenda_kind(Ctx, W, C, Kind).

flaw_index(lcfr, Costs, _, I) :-
    min_cost_index(Costs, I).
flaw_index(zlifo, Costs, _, I) :-
    min_cost_index(Costs, I0),
    nth1(I0, Costs, C0-_),
    (   number(C0),
        C0 =< 1
    ->  I = I0
    ;   member(C-I1, Costs),
        number(C)
    ->  I = I1
    ;   I = I0
    ).
min_cost_index([C0-I0|Cs], I) :-
    min_cost_index(Cs, C0, I0, I).

min_cost_index([], _, I, I).
min_cost_index([C-J|Cs], B0, K0, I) :-
    (   cost_less(C, B0)
    ->  min_cost_index(Cs, C, J, I)
    ;   min_cost_index(Cs, B0, K0, I)
    ).

cost_less(A, B) :-
    B == inf,
    A \== inf.
cost_less(A, B) :-
    number(A),
    number(B),
    A < B.

%   LCFR: the number of ways to resolve a flaw.  A new step counts as
%   many ways as it has reachable ground instances adding the condition,
%   so a condition only a new step can achieve is not mistaken for a
%   forced choice.
flaw_cost(Ctx, W, Adders, C, N, Cost) :-
    agenda_kind(Ctx, W, C, Kind),
    (   Kind == fluent
    ->  other_achievers(Ctx, C, Others),
        steps_having(Ctx, Adders, N, C, FromSteps),
        Cost is Others + FromSteps
    ;   condition_solutions(Ctx, Kind, C, Cost, _)
    ).

%   Costs: Cost-I for the I-th goal of an agenda of fluents, from I0 on,
%   its flaw_cost/6 with Adders, an index with no lifted step; a ground
%   condition's steps are one look-up in the index's map.
fluent_flaw_costs([], _, _, _, []).
fluent_flaw_costs([goal(C, N)|Gs], I, Ctx, Adders, [Cost-I|Costs]) :-
    (   ground(C)
    ->  other_achievers(Ctx, C, Others),
        Adders = index(_, Map, _, Ord),
        (   memberchk(C-Bits, Map)
        ->  before_mask(N, Ord, Mask),
            Cost is Others + popcount(Bits /\ Mask)
        ;   Cost = Others
        )
    ;   flaw_cost(Ctx, 0, Adders, C, N, Cost)
    ),
    I1 is I + 1,
    fluent_flaw_costs(Gs, I1, Ctx, Adders, Costs).

new_step_count(Ctx, P, Count) :-
    ctx_relaxed(Ctx, h(_, ByPI, _, Achievers)),
    (   ground(P)
    ->  (   trie_lookup(Achievers, P, Count0)
        ->  Count = Count0
        ;   Count = 0
        )
    ;   pi_of(P, PI),
        get_assoc(PI, ByPI, Atoms)
    ->  aggregate_all(sum(K), ( member(A-_, Atoms),
                                \+ A \= P,
                                trie_lookup(Achievers, A, K)
                              ),
                      Count)
    ;   Count = 0
    ).

%   Count: the ways to support open condition P that do not depend on
%   the plan, the atoms of Start that could and the reachable ground
%   instances adding it (new_step_count/3); memoised for a ground P (in
%   the context's trie, under a key no domain goal has): LCFR asks for
%   every open condition of every plan.
other_achievers(Ctx, P, Count) :-
    (   ground(P)
    ->  ctx_memo(Ctx, Memo),
        Key = '$pop_other_achievers'(P),
        (   trie_lookup(Memo, Key, Count0)
        ->  Count = Count0
        ;   other_achievers_(Ctx, P, Count),
            trie_insert(Memo, Key, Count)
        )
    ;   other_achievers_(Ctx, P, Count)
    ).

other_achievers_(Ctx, P, Count) :-
    aggregate_all(count, start_achiever(Ctx, P), FromStart),
    new_step_count(Ctx, P, Steps),
    Count is FromStart + Steps.

%   An atom of Start that could support open condition P, without
%   binding P (steps_having/5 counts the steps that could).
start_achiever(Ctx, P) :-
    start_atom(Ctx, P, Atom),
    \+ Atom \= P.

%!  has_effect(+Ctx, +Relation, +Action, +P) is semidet.
%
%   Action has an effect of Relation (`achieves` or `deletes`) that
%   unifies with P; nothing is bound.  The effects of a ground action
%   are looked up once per call and kept in the context's memo (under a
%   key no domain goal has): a step's effects are asked about for every
%   open condition and link of every plan it is in.  A lifted action
%   asks the domain, where its effects are bound together with it.

has_effect(Ctx, Relation, A, P) :-
    (   ground(A)
    ->  action_effects(Ctx, Relation, A, Es),
        \+ \+ memberchk(P, Es)
    ;   ctx_domain(Ctx, Domain),
        Goal =.. [Relation, A, E],
        \+ \+ ( Domain:Goal,
                 E = P
               )
    ).

%   Es: the effects of Relation of the ground action A, memoised.
action_effects(Ctx, Relation, A, Es) :-
    (   Relation == deletes,
        ctx_deletes(Ctx, false)
    ->  Es = []
    ;   action_effects_memo(Ctx, Relation, A, Es)
    ).

action_effects_memo(Ctx, Relation, A, Es) :-
    ctx_memo(Ctx, Memo),
    Key = '$pop_effects'(Relation, A),
    (   trie_lookup(Memo, Key, Es0)
    ->  Es = Es0
    ;   ctx_domain(Ctx, Domain),
        Goal =.. [Relation, A, E],
        findall(E, Domain:Goal, Es),
        trie_insert(Memo, Key, Es)
    ).

%!  resolve_goal(+Kind, +Ctx, +DB, +Goal, +Plan0, -Plan, -New) is nondet.
%
%   New says what the refinement added, for threat detection:
%   link(Link), step(Step, Link, Waiting) (Waiting: how many of the new
%   step's open conditions are not fluents) or nothing.

resolve_goal(fluent, Ctx, DB, goal(P, N), Plan0, Plan, New) :-
    Plan0 = plan(As0, Os0, Ls0, Agenda0, DC0),
    (   % a new step
        length(As0, NSteps),
        NSteps < DB,
        next_index(As0, K),
        grow_orderings(K, Os0, Os1),
        ctx_domain(Ctx, Domain),
        Domain:achieves(A, P),
        step_preconditions(Domain, A, Ps),
        add_order(K, N, Os1, Os),
        Link = cl(K, P, N),
        add_conditions(Ctx, Ps, K, Agenda1, NewWaiting, DC0, DC),
        append(Agenda1, Agenda0, Agenda),
        Plan = plan([act(K, A)|As0], Os, [Link|Ls0], Agenda, DC),
        New = step(K, Link, NewWaiting)
    ;   % an existing step
        member(act(M, A), As0),
        M \== N,
        \+ before(N, M, Os0),
        ctx_domain(Ctx, Domain),
        Domain:achieves(A, P),
        add_order(M, N, Os0, Os),
        Link = cl(M, P, N),
        Plan = plan(As0, Os, [Link|Ls0], Agenda0, DC0),
        New = link(Link)
    ;   % Start
        start_atom(Ctx, P, P),
        Link = cl(start, P, N),
        Plan = plan(As0, Os0, [Link|Ls0], Agenda0, DC0),
        New = link(Link)
    ).
resolve_goal(Kind, Ctx, _DB, goal(C, _), Plan, Plan, nothing) :-
    Kind \== fluent,
    condition_solutions(Ctx, Kind, C, Count, Sols),
    (   Count == inf
    ->  ctx_domain(Ctx, Domain),
        call(Domain:C)
    ;   member(C, Sols)
    ).

next_index(As, K) :-
    largest_index(As, 0, Max),
    K is Max + 1.

largest_index([], M, M).
largest_index([act(I, _)|As], M0, M) :-
    M1 is max(M0, I),
    largest_index(As, M1, M).

%   Ps: the preconditions of A, each clause's in turn; an action with no
%   clause is an error (checked when there is no answer: an action with
%   answers has a clause).
step_preconditions(Domain, A, Ps) :-
    (   Domain:preconditions(A, Ps)
    *-> true
    ;   must_have_preconditions(Domain, A),
        fail
    ).

must_have_preconditions(Domain, A) :-
    (   \+ \+ clause(Domain:preconditions(A, _), _)
    ->  true
    ;   existence_error(preconditions, Domain:A)
    ).

%!  add_conditions(+Ctx, +Conditions, +N, -Agenda, -Waiting, +DC0, -DC) is nondet.
%
%   Agenda holds the goals of step N for Conditions, Waiting of them
%   not fluents; derived relations are expanded (one clause per
%   solution), inequalities join the constraints.

add_conditions(Ctx, Cs, N, Agenda, W, DC0, DC) :-
    (   condition_kinds(Ctx, Cs, goals(W0))
    ->  conditions_goals(Cs, N, Agenda),
        W = W0,
        DC = DC0
    ;   add_conditions(Cs, Ctx, N, Agenda, 0, W, DC0, DC)
    ).

%   Kinds: goals(W) when each of the conditions Cs becomes a goal (none
%   is an inequality or derived), W of them not fluents; `other`
%   otherwise.  A condition's kind is its predicate's (classify/3), so
%   Kinds depends only on the variant of Cs and is memoised in the
%   context's trie (under a key no domain goal has): the same
%   preconditions come with every new step of an action.  The
%   conditions are classified in order up to the first that is not a
%   goal, as add_conditions/8 does, so one it would not reach is not
%   classified.
condition_kinds(Ctx, Cs, Kinds) :-
    ctx_memo(Ctx, Memo),
    Key = '$pop_condition_kinds'(Cs),
    (   trie_lookup(Memo, Key, Kinds0)
    ->  Kinds = Kinds0
    ;   goal_kinds(Cs, Ctx, 0, Kinds),
        trie_insert(Memo, Key, Kinds)
    ).

goal_kinds([], _, W, goals(W)).
goal_kinds([C|Cs], Ctx, W0, Kinds) :-
    classify(Ctx, C, Kind),
    (   ( Kind == inequality ; Kind == derived )
    ->  Kinds = other
    ;   Kind == fluent
    ->  goal_kinds(Cs, Ctx, W0, Kinds)
    ;   W1 is W0 + 1,
        goal_kinds(Cs, Ctx, W1, Kinds)
    ).

conditions_goals([], _, []).
conditions_goals([C|Cs], N, [goal(C, N)|Gs]) :-
    conditions_goals(Cs, N, Gs).

add_conditions([], _, _, [], W, W, DC, DC).
add_conditions([C|Cs], Ctx, N, Agenda, W0, W, DC0, DC) :-
    classify(Ctx, C, Kind),
    (   Kind == inequality
    ->  add_constraint(C, DC0, DC1),
        add_conditions(Cs, Ctx, N, Agenda, W0, W, DC1, DC)
    ;   Kind == derived
    ->  ctx_domain(Ctx, Domain),
        Domain:(C <- Body),
        body_conditions(Body, Bs),
        append(Bs, Cs, Cs1),
        add_conditions(Cs1, Ctx, N, Agenda, W0, W, DC0, DC)
    ;   Agenda = [goal(C, N)|Agenda1],
        (   Kind == fluent
        ->  W1 = W0
        ;   W1 is W0 + 1
        ),
        add_conditions(Cs, Ctx, N, Agenda1, W1, W, DC0, DC)
    ).

add_constraint(X \= Y, DC0, DC) :-
    (   X == Y
    ->  fail
    ;   X \= Y
    ->  DC = DC0
    ;   DC = [X \= Y|DC0]
    ).

%!  check_constraints(+DC0, -DC) is semidet.
%
%   Fails if a constraint is violated (its sides became identical); drops
%   those that can no longer be violated (their sides no longer unify).

check_constraints([], []).
check_constraints([C|Cs0], Cs) :-
    add_constraint(C, Cs1, Cs),
    check_constraints(Cs0, Cs1).

%!  propagate(+Ctx, +Plan0, +Waiting0, -Plan, -Waiting) is nondet.
%
%   Check the constraints, then prove every waiting static relation or
%   test that has few enough solutions, branching on them, until none is
%   left that is cheap.  Waiting0 and Waiting count the open conditions
%   of Plan0 and Plan that are not fluents.

propagate(Ctx, plan(As, Os, Ls, Agenda0, DC0), W0, Plan, W) :-
    check_constraints(DC0, DC1),
    eager_solutions_limit(Limit),
    (   W0 > 0,
        select(goal(C, _), Agenda0, Agenda1),
        classify(Ctx, C, Kind),
        Kind \== fluent,
        condition_solutions(Ctx, Kind, C, Count, Sols),
        Count \== inf,
        Count =< Limit
    ->  member(C, Sols),
        W1 is W0 - 1,
        propagate(Ctx, plan(As, Os, Ls, Agenda1, DC1), W1, Plan, W)
    ;   \+ ground(As),
        member(act(_, A), As),
        \+ ground(A),
        step_instances(Ctx, A, DC1, Limit, Instances),
        \+ forall(member(I, Instances), I =@= A)
    ->  member(A, Instances),
        propagate(Ctx, plan(As, Os, Ls, Agenda0, DC1), W0, Plan, W)
    ;   \+ ( ctx_prune(Ctx, true),
             member(act(_, A), As),
             no_effect_step(Ctx, A)
           ),
        Plan = plan(As, Os, Ls, Agenda0, DC1),
        W = W0
    ).

%   A ground step whose every effect leaves a state where it applies as
%   it was: each atom it adds is among its preconditions (it held
%   already) and each atom it deletes it adds again (a PDDL action adds
%   after it deletes), such as a move from a room to itself.  No plan
%   needs one: its links can come from the producers of its
%   preconditions.  Memoised in the context's trie.
no_effect_step(Ctx, A) :-
    ground(A),
    ctx_memo(Ctx, Memo),
    Key = '$pop_no_effect'(A),
    (   trie_lookup(Memo, Key, Answer0)
    ->  Answer = Answer0
    ;   ctx_domain(Ctx, Domain),
        action_effects(Ctx, achieves, A, Adds),
        action_effects(Ctx, deletes, A, Dels),
        (   forall(member(D, Dels), memberchk(D, Adds)),
            forall(Domain:preconditions(A, Ps),
                   forall(member(E, Adds), memberchk(E, Ps)))
        ->  Answer = true
        ;   Answer = false
        ),
        trie_insert(Memo, Key, Answer)
    ),
    Answer == true.

%   The reachable ground instances of a step's action that respect the
%   constraints, when there are at most Limit of them; fails otherwise.
%   A step with few of them is grounded at once, so its open conditions
%   are costed exactly and never need separation.  The enumeration stops
%   at the first instance past Limit: most lifted steps have many.
%   They depend only on the variant of A and its constraints, so they
%   are memoised in the context's trie (`many` past Limit).
step_instances(Ctx, A, DC, Limit, Instances) :-
    ctx_memo(Ctx, Memo),
    term_variables(A, Vs),
    include(constrains(Vs), DC, Relevant),
    Key = '$pop_step_instances'(A, Relevant),
    (   trie_lookup(Memo, Key, Found0)
    ->  Found = Found0
    ;   instance_candidates(Ctx, A, Candidates),
        (   matching_instances(Candidates, A, Relevant, Limit, Found1)
        ->  Found = Found1
        ;   Found = many
        ),
        trie_insert(Memo, Key, Found)
    ),
    Found \== many,
    Instances = Found.

%   The candidates (ground) that unify with A and respect Relevant, in
%   order; fails once more than Left of them are found.
matching_instances([], _, _, _, []).
matching_instances([I|Is], A, Relevant, Left, Instances) :-
    (   \+ \+ ( A = I,
                check_constraints(Relevant, _)
              )
    ->  Left > 0,
        Left1 is Left - 1,
        Instances = [I|Instances1],
        matching_instances(Is, A, Relevant, Left1, Instances1)
    ;   matching_instances(Is, A, Relevant, Left, Instances)
    ).

constrains(Vs, C) :-
    term_variables(C, CVs),
    member(V, CVs),
    member(W, Vs),
    V == W,
    !.

                 /*******************************
                 *          ORDERINGS           *
                 *******************************/

%   Inside the search a plan's orderings are ord(Succ, Pred): argument I
%   of Succ (of Pred) is the set of steps after (before) step I, an
%   integer with bit J set for step J, so a precedence test is one
%   arg/3 and one bit test, and adding an ordering with its transitive
%   closure a step per step whose set changes (add_order/4).  Both terms
%   have one argument per step index up to the largest, so the
%   representation is a function of the ordered set Os: plans whose Os
%   are equal have equal orderings, and a plan's key (plan_key/3) tells
%   the same plans apart as it would with Os.  pop_search/5 converts at
%   its ends (orderings_in/3, orderings_out/2).

%!  orderings_in(+As, +Os, -Ord) is det.
%
%   Ord is the ordered set Os of `N1 < N2` of a plan with steps As as
%   ord(Succ, Pred).

orderings_in(As, Os, ord(Succ, Pred)) :-
    foldl([act(N, _), M0, M]>>(M is max(M0, N)), As, 0, K0),
    foldl([X < Y, M0, M]>>(M is max(M0, max(X, Y))), Os, K0, K),
    msort(Os, Sorted),
    pairs_bits(Sorted, SuccBits),
    maplist([X < Y, Y-X]>>true, Os, Reversed),
    keysort(Reversed, ByLater),
    pairs_bits(ByLater, PredBits),
    findall(I, between(1, K, I), Is),
    bit_args(Is, SuccBits, S),
    bit_args(Is, PredBits, P),
    Succ =.. [s|S],
    Pred =.. [p|P].

%   Bits: I-Set for the pairs I-J (or I < J), sorted on I, Set the J.
pairs_bits([], []).
pairs_bits([Pair|Pairs], [I-Set|Bits]) :-
    pair_ends(Pair, I, J),
    B0 is (1 << J),
    same_first_bits(Pairs, I, B0, Set, Rest),
    pairs_bits(Rest, Bits).

same_first_bits([Pair|Pairs], I, B0, Set, Rest) :-
    pair_ends(Pair, I1, J),
    I1 == I,
    !,
    B1 is B0 \/ (1 << J),
    same_first_bits(Pairs, I, B1, Set, Rest).
same_first_bits(Pairs, _, Set, Set, Pairs).

pair_ends(I < J, I, J).
pair_ends(I-J, I, J).

%   Args: the set of each index of Is, 0 for one not in Bits.
bit_args([], _, []).
bit_args([I|Is], Bits0, [B|Bs]) :-
    (   Bits0 = [I-B|Bits]
    ->  true
    ;   B = 0,
        Bits = Bits0
    ),
    bit_args(Is, Bits, Bs).

%!  orderings_out(+Ord, -Os) is det.
%
%   Os is the ordered set of `N1 < N2` that Ord holds.

orderings_out(ord(Succ, _), Os) :-
    functor(Succ, _, K),
    findall(X < Y, ( between(1, K, X),
                     arg(X, Succ, Bits),
                     Bits =\= 0,
                     between(1, K, Y),
                     getbit(Bits, Y) =:= 1
                   ),
            Os).

%   Ord with room for steps up to index K.
grow_orderings(K, Ord0, Ord) :-
    Ord0 = ord(Succ0, Pred0),
    functor(Succ0, _, K0),
    (   K =< K0
    ->  Ord = Ord0
    ;   N is K - K0,
        zeros(N, Zeros),
        Succ0 =.. [s|S0],
        Pred0 =.. [p|P0],
        append(S0, Zeros, S),
        append(P0, Zeros, P),
        Succ =.. [s|S],
        Pred =.. [p|P],
        Ord = ord(Succ, Pred)
    ).

zeros(N, Zeros) :-
    (   N =:= 0
    ->  Zeros = []
    ;   Zeros = [0|Zeros1],
        N1 is N - 1,
        zeros(N1, Zeros1)
    ).

%!  before(+A, +B, +Ord) is semidet.
%
%   A necessarily precedes B.

before(A, B, ord(Succ, _)) :-
    (   A == start
    ->  B \== start
    ;   B == finish
    ->  A \== finish
    ;   integer(A),
        integer(B)
    ->  arg(A, Succ, Bits),
        getbit(Bits, B) =:= 1
    ).

%!  add_order(+A, +B, +Ord0, -Ord) is semidet.
%
%   Ord is Ord0 with A before B, transitively closed; fails on a cycle.

add_order(A, B, Ord0, Ord) :-
    (   A == B
    ->  fail
    ;   ( B == start ; A == finish )
    ->  fail
    ;   ( A == start ; B == finish )
    ->  Ord = Ord0
    ;   before(A, B, Ord0)
    ->  Ord = Ord0
    ;   before(B, A, Ord0)
    ->  fail
    ;   Ord0 = ord(Succ0, Pred0),
        arg(A, Pred0, PA0),
        arg(B, Succ0, SB0),
        Befores is PA0 \/ (1 << A),
        Afters is SB0 \/ (1 << B),
        close_bits(Succ0, Befores, Afters, Succ),
        close_bits(Pred0, Afters, Befores, Pred),
        Ord = ord(Succ, Pred)
    ).

%   Sets is Sets0 with the steps Bits added to the set of every step
%   in Members.  Sets is a fresh copy of Sets0, changed in place
%   (setarg/3) at the members only, so the cost is one copy in C and a
%   step per member, not a step per step of the plan; Sets0 is left as
%   it was.
close_bits(Sets0, Members, Bits, Sets) :-
    duplicate_term(Sets0, Sets),
    add_to_members(Members, Sets, Bits).

add_to_members(Members, Sets, Bits) :-
    (   Members =:= 0
    ->  true
    ;   I is lsb(Members),
        arg(I, Sets, B0),
        B is B0 \/ Bits,
        setarg(I, Sets, B),
        Rest is Members /\ (Members - 1),
        add_to_members(Rest, Sets, Bits)
    ).

%   S can come between A and B.
possibly_between(S, A, B, Os) :-
    S \== A,
    S \== B,
    \+ before(S, A, Os),
    \+ before(B, S, Os).

                 /*******************************
                 *           THREATS            *
                 *******************************/

all_threats(Ctx, plan(As, Os, Ls, Agenda, DC), Threats) :-
    findall(T, ( member(L, Ls),
                 link_threat(Ctx, plan(As, Os, Ls, Agenda, DC), L, T)
               ),
            Threats).

%   The threats to what a refinement added (New, as resolve_goal/7
%   says) in Plan, Dels the deletes index (plan_effects/3) of the
%   parent's steps: the steps that threaten the new link, in the order
%   of the steps, then the links the new step threatens, in the order
%   of the links.  The same threats in the same order as link_threat/4
%   and threatens/5 find, but a link's threateners come from the index,
%   a bit test each, not a look at every step's deletes.
new_threats(_, nothing, _, _, []).
new_threats(Ctx, link(L), Plan, Dels, Threats) :-
    link_threats(Ctx, Plan, Dels, none, L, Threats).
new_threats(Ctx, step(K, L, _), Plan, Dels, Threats) :-
    Plan = plan(As, Os, Ls, _, _),
    memberchk_step(K, As, Act),
    (   ctx_deletes(Ctx, false)
    ->  Threats = []
    ;   link_threats(Ctx, Plan, Dels, act(K, Act), L, Threats1),
        (   ground(Act)
        ->  % the new step's deletes, looked up once for all the links
            action_effects(Ctx, deletes, Act, KDels),
            step_threats(Ls, KDels, K, Os, Threats2)
        ;   findall(threat(K, L1), ( member(L1, Ls),
                                     threatens(Ctx, Os, K, Act, L1)
                                   ),
                    Threats2)
        ),
        append(Threats1, Threats2, Threats)
    ).

%   threat(S, L) for each step S of Plan, in order, that may come
%   between the ends of link L and deletes what unifies with its
%   fluent, Dels the deletes index of the steps but New (a new step
%   act(K, Action), or `none`): the steps that delete it, less the
%   link's ends, the steps before its producer and those after its
%   consumer (possibly_between/4).
link_threats(Ctx, plan(As, Ord, _, _, _), eff(Map, Lifted), New, cl(A, P, B), Threats) :-
    (   ctx_deletes(Ctx, true)
    ->  effect_step_bits(Ctx, index(deletes, Map, Lifted, Ord), P, Bits0),
        (   New = act(K, Act),
            has_effect(Ctx, deletes, Act, P)
        ->  Bits is Bits0 \/ (1 << K)
        ;   Bits = Bits0
        ),
        Ord = ord(Succ, Pred),
        end_mask(A, Pred, MA),
        end_mask(B, Succ, MB),
        Candidates is Bits /\ \ (MA \/ MB),
        steps_in_set(As, Candidates, cl(A, P, B), Threats)
    ;   Threats = []
    ).

%   Mask: step N and the steps of its set in Sets (its predecessors or
%   successors); none for start or finish.
end_mask(N, Sets, Mask) :-
    (   integer(N)
    ->  arg(N, Sets, S),
        Mask is S \/ (1 << N)
    ;   Mask = 0
    ).

steps_in_set(As, Set, L, Threats) :-
    (   Set =:= 0
    ->  Threats = []
    ;   As = [act(S, _)|As1],
        (   getbit(Set, S) =:= 1
        ->  Threats = [threat(S, L)|Threats1],
            Set1 is Set /\ \ (1 << S)
        ;   Threats = Threats1,
            Set1 = Set
        ),
        steps_in_set(As1, Set1, L, Threats1)
    ).

%   threat(K, Link) for each link of Ls, in order, whose fluent unifies
%   with one of Dels, the deletes of step K, and that K may come
%   between: what threatens/5 finds.
step_threats([], _, _, _, []).
step_threats([L|Ls], Dels, K, Os, Threats) :-
    L = cl(A, P, B),
    (   \+ \+ memberchk(P, Dels),
        possibly_between(K, A, B, Os)
    ->  Threats = [threat(K, L)|Threats1]
    ;   Threats = Threats1
    ),
    step_threats(Ls, Dels, K, Os, Threats1).

link_threat(Ctx, plan(As, Os, _, _, _), L, threat(S, L)) :-
    ctx_deletes(Ctx, true),
    member(act(S, Act), As),
    threatens(Ctx, Os, S, Act, L).

is_threat(Ctx, plan(As, Os, _, _, _), threat(S, L)) :-
    ctx_deletes(Ctx, true),
    L = cl(A, P, B),
    possibly_between(S, A, B, Os),
    memberchk_step(S, As, Act),
    has_effect(Ctx, deletes, Act, P).

%   Step S, of action Act, threatens the link if it may come between
%   its ends and deletes something that unifies with the link's fluent.
threatens(Ctx, Os, S, Act, cl(A, P, B)) :-
    possibly_between(S, A, B, Os),
    has_effect(Ctx, deletes, Act, P).

memberchk_step(S, As, Act) :-
    memberchk(act(S, Act), As).

%!  resolve_threat(+Ctx, +S, +Link, +Plan0, -Plan) is nondet.
%
%   Demotion (S before the link's producer), promotion (S after its
%   consumer), or separation (every delete of S that unifies with the
%   link's fluent is kept distinct from it).

resolve_threat(Ctx, S, cl(A, P, B), plan(As, Os0, Ls, Ag, DC0), Plan) :-
    (   add_order(S, A, Os0, Os),
        Plan = plan(As, Os, Ls, Ag, DC0)
    ;   add_order(B, S, Os0, Os),
        Plan = plan(As, Os, Ls, Ag, DC0)
    ;   memberchk_step(S, As, Act),
        ctx_domain(Ctx, Domain),
        findall(Act-Q, Domain:deletes(Act, Q), Pairs),
        separate(Pairs, Act, P, DC0, DC),
        Plan = plan(As, Os0, Ls, Ag, DC)
    ).

separate([], _, _, DC, DC).
separate([Act1-Q|Pairs], Act, P, DC0, DC) :-
    (   Q \= P
    ->  DC1 = DC0
    ;   Act1 =@= Act
    ->  Act1 = Act,
        Q \== P,
        DC1 = [Q \= P|DC0]
    ;   fail
    ),
    separate(Pairs, Act, P, DC1, DC).

                 /*******************************
                 *      FORWARD CHAINING        *
                 *******************************/

%   search(forward): forward-chaining partial-order planning after
%   Coles, Coles, Fox & Long's POPF (ICAPS 2010).  The search runs over
%   states, a state an integer with bit I set for atom I true, from the
%   start state, applying the ground action instances of the relaxed
%   pass (their every precondition, static relation and test decided
%   once, when the task is compiled), greedy best-first on hFF from the
%   state with FF's helpful actions (Hoffmann & Nebel 2001) first among
%   equals.  The plan it returns is partially ordered: each step is
%   ordered only after the steps it must follow (forward_plan/3), so any
%   linearisation works, as for the other strategies.
%
%   ftask(Ops, Goal, S0, Atoms, Numbers, Goals): Ops is ops(Table,
%   Triggers, Free, Counts, NAtoms, GoalIs, GoalMarks), where Table is
%   a term whose argument I is operator I, op(I, Action, Pre, Add, Del,
%   Lists), the sets as integers over the atom numbers and Lists
%   lists(PreIs, AddIs, DelIs, FluidIs) the same sets as lists, and the
%   fluid preconditions (fluid_preconditions/3); Triggers a term whose
%   argument N+1 lists the operators with atom N among their fluid
%   preconditions, Free those with none; Counts a term whose argument I
%   is the number of operator I's fluid preconditions; NAtoms the number
%   of atoms; GoalIs the goals' numbers and GoalMarks a term whose argument
%   N+1 is g for a goal, else n.  Goal is the set of the goals, S0 the
%   start state's; Atoms a term whose argument I+1 is atom I, Numbers an
%   assoc from atom to number; Goals the goal atoms in agenda order.  A
%   forward run keeps fseen(Task, Reached, Closed) in the place of a set
%   of plans seen: the tries of the states queued and expanded.
%
%   The task applies only when the plan to complete is empty (no steps,
%   links or constraints), its goals ground fluents, the start state
%   ground and every reachable action instance ground with ground
%   effects; forward_task/3 fails otherwise.

forward_task(Ctx, Roots, ftask(Ops, Goal, S0, Atoms, Numbers, Goals)) :-
    Roots = [node(plan([], _, [], Agenda, []), [], _, _, _)],
    maplist(ground_finish_fluent(Ctx), Agenda, Goals),
    ctx_start(Ctx, Start),
    assoc_to_values(Start, StateLists),
    append(StateLists, State),
    ground(State),
    ctx_relaxed(Ctx, h(_, _, Actions, _)),
    assoc_to_values(Actions, Runs),
    findall(A, ( member(_-Instances, Runs),
                 member(A, Instances)
               ),
            All),
    ground(All),
    maplist(instance_operators(Ctx), All, OpLists),
    append(OpLists, Ops0),
    findall(P, ( member(o(_, Ps, As, Ds), Ops0),
                 ( member(P, Ps) ; member(P, As) ; member(P, Ds) )
               ),
            OpAtoms),
    append([State, Goals, OpAtoms], AllAtoms),
    sort(AllAtoms, Sorted),
    atom_numbers(Sorted, 0, Pairs),
    list_to_assoc(Pairs, Numbers),
    Atoms =.. [atoms|Sorted],
    atoms_set(State, Numbers, S0, _),
    length(Ops0, NOps),
    numlist_from(1, NOps, Ids),
    maplist(numbered_operator(Numbers), Ids, Ops0, OpList0),
    foldl([op(_, _, _, _, Del, _), D0, D]>>(D is D0 \/ Del), OpList0, 0, Deleted),
    Rigid is S0 /\ \ Deleted,
    maplist(fluid_preconditions(Rigid), OpList0, OpList),
    Table =.. [table|OpList],
    length(Sorted, NAtoms),
    operator_triggers(OpList, NAtoms, Triggers, Free),
    maplist([op(_, _, _, _, _, lists(_, _, _, FIs)), C]>>length(FIs, C), OpList, Cs),
    Counts =.. [counts|Cs],
    atoms_set(Goals, Numbers, Goal, GoalIs),
    length(Marks, NAtoms),
    foldl(goal_mark(GoalIs), Marks, 0, _),
    GoalMarks =.. [goals|Marks],
    Ops = ops(Table, Triggers, Free, Counts, NAtoms, GoalIs, GoalMarks).

%   The fluid preconditions of an operator: those an operator deletes or
%   the start state lacks.  The others (depot's at(hoist0, depot0)) hold
%   in every reachable state: the relaxation need not count them, and
%   they would wake every operator of the place in every evaluation.
fluid_preconditions(Rigid, op(Id, A, Pre, Add, Del, lists(PIs, AIs, DIs)),
                    op(Id, A, Pre, Add, Del, lists(PIs, AIs, DIs, FIs))) :-
    exclude(in_set(Rigid), PIs, FIs).

in_set(Set, N) :-
    getbit(Set, N) =:= 1.

ground_finish_fluent(Ctx, goal(C, N), C) :-
    N == finish,
    ground(C),
    classify(Ctx, C, fluent).

%   o(Action, Pres, Adds, Dels) for each way to apply the ground Action:
%   each preconditions/2 clause, each derived expansion, whose checks
%   hold and whose fluents are ground.  Fails when one is not ground.
instance_operators(Ctx, A, Ops) :-
    ctx_domain(Ctx, Domain),
    action_effects(Ctx, achieves, A, Adds0),
    action_effects(Ctx, deletes, A, Dels0),
    ground(Adds0-Dels0),
    sort(Adds0, Adds),
    sort(Dels0, Dels),
    findall(Fs, ( Domain:preconditions(A, Ps),
                  expand_conditions(Ctx, Ps, Fs, Ks),
                  forall(member(K, Ks), exact_check(Ctx, K))
                ),
            Alternatives),
    ground(Alternatives),
    findall(o(A, Pres, Adds, Dels), ( member(Fs, Alternatives),
                                      sort(Fs, Pres)
                                    ),
            Ops0),
    sort(Ops0, Ops).

exact_check(_, inequality-(X \= Y)) :-
    X \= Y.
exact_check(Ctx, static-C) :-
    static_solutions(Ctx, C, Sols),
    memberchk(C, Sols).
exact_check(Ctx, test-C) :-
    ctx_domain(Ctx, Domain),
    \+ \+ call(Domain:C).

goal_mark(GoalIs, Mark, N, N1) :-
    (   memberchk(N, GoalIs)
    ->  Mark = g
    ;   Mark = n
    ),
    N1 is N + 1.

atom_numbers([], _, []).
atom_numbers([A|As], I, [A-I|Pairs]) :-
    I1 is I + 1,
    atom_numbers(As, I1, Pairs).

numlist_from(I, N, Is) :-
    (   I > N
    ->  Is = []
    ;   I1 is I + 1,
        Is = [I|Is1],
        numlist_from(I1, N, Is1)
    ).

numbered_operator(Numbers, Id, o(A, Ps, As, Ds),
                  op(Id, A, Pre, Add, Del, lists(PIs, AIs, DIs))) :-
    atoms_set(Ps, Numbers, Pre, PIs),
    atoms_set(As, Numbers, Add, AIs),
    atoms_set(Ds, Numbers, Del, DIs).

%   Triggers: argument N+1 the operators (their numbers) with atom N
%   among their preconditions.
operator_triggers(OpList, NAtoms, Triggers, Free) :-
    findall(N-Id, ( member(op(Id, _, _, _, _, lists(_, _, _, FIs)), OpList),
                    member(N, FIs)
                  ),
            Pairs0),
    keysort(Pairs0, Pairs),
    group_pairs_by_key(Pairs, Groups),
    Last is NAtoms - 1,
    trigger_args(0, Last, Groups, Args),
    Triggers =.. [triggers|Args],
    findall(Id, member(op(Id, _, _, _, _, lists(_, _, _, [])), OpList), Free).

trigger_args(N, Last, Groups, Args) :-
    (   N > Last
    ->  Args = []
    ;   (   Groups = [N-Ids|Groups1]
        ->  Args = [Ids|Args1]
        ;   Groups1 = Groups,
            Args = [[]|Args1]
        ),
        N1 is N + 1,
        trigger_args(N1, Last, Groups1, Args1)
    ).

atoms_set(Atoms, Numbers, Set, Is) :-
    maplist(atom_number_in(Numbers), Atoms, Is),
    foldl(add_bit, Is, 0, Set).

atom_number_in(Numbers, A, I) :-
    get_assoc(A, Numbers, I).

add_bit(I, S0, S) :-
    S is S0 \/ (1 << I).

%   The root: the start state, reached in no steps.
start_forward(Task, Queues, 1, fseen(Task, Reached, Closed)) :-
    Task = ftask(_, _, S0, _, _, _),
    trie_new(Reached),
    trie_new(Closed),
    trie_insert(Reached, S0),
    empty_heap(Pref),
    empty_heap(All0),
    add_to_heap(All0, 0, fnode(S0, 0, []), All),
    Queues = queues(All, Pref, 0, inf, false).

%   Lazy greedy best-first search with preferred operators, as Fast
%   Downward's (Richter & Helmert, ICAPS 2009): a state is evaluated
%   when it leaves an open list; its children join the list of all
%   children and, when they come by a helpful action (one adding a goal
%   of the first layer of the state's relaxed plan), the list of
%   preferred ones too, each under its parent's hFF, the oldest first
%   among equals.  The lists take turns, except that after a state with
%   a lower hFF than any before, the preferred list is taken the next
%   boost_expansions/1 times.  Queues is queues(All, Preferred, Boost,
%   BestH, Cut).  A state is queued once (Reached) and expanded once
%   (Closed), as in Fast Downward: searching a state again when it is
%   reached by a shorter path made depot 05 of bench/ipc take 3.6 times
%   the expansions.  A state whose plan would pass the depth bound is
%   not expanded (Cut becomes true), nor is one the relaxation cannot
%   take to the goals; each counts as expanded.  Without a cut, running
%   out of states proves there is no plan; after one it does not (a
%   state cut may have a shorter path not taken), so the run then ends
%   as paused(done, ...) and its turns pass to the other runs.
boost_expansions(1000).

forward_search(Queues0, Seq0, Ctx, Limits, Seen, Counts0, Outcome) :-
    Limits = limits(DB, _, _, _),
    Counts0 = counts(Expanded0, Generated0),
    Seen = fseen(Task, Reached, Closed),
    Queues0 = queues(All0, Pref0, _, _, Cut),
    (   heap_size(All0, 0),
        heap_size(Pref0, 0)
    ->  Empty = true
    ;   Empty = false
    ),
    (   Empty == true,
        Cut == true
    ->  Outcome = paused(done, Seq0, Counts0)
    ;   search_stops(Empty, Queues0, Seq0, Limits, Counts0, Outcome0)
    ->  Outcome = Outcome0
    ;   take_forward(Queues0, fnode(S, G, Path), Queues1),
        trie_insert(Closed, S)
    ->  Expanded is Expanded0 + 1,
        Task = ftask(Ops, Goal, _, _, _, _),
        G1 is G + 1,
        (   Goal /\ S =:= Goal
        ->  reverse(Path, Sequence),
            forward_plan(Ctx, Task, Sequence, Plan),
            Outcome = found(Plan, counts(Expanded, Generated0))
        ;   G1 > DB
        ->  Queues1 = queues(All1, Pref1, Boost1, BestH1, _),
            forward_search(queues(All1, Pref1, Boost1, BestH1, true), Seq0, Ctx, Limits,
                           Seen, counts(Expanded, Generated0), Outcome)
        ;   relaxed_plan(Ops, Goal, S, H, Layer1, Applicable)
        ->  boost_on_progress(H, Queues1, Queues2),
            foldl(push_forward(S, G1, Path, H, Layer1, Reached), Applicable,
                  Queues2-Seq0-Generated0, Queues-Seq-Generated),
            forward_search(Queues, Seq, Ctx, Limits, Seen,
                           counts(Expanded, Generated), Outcome)
        ;   forward_search(Queues1, Seq0, Ctx, Limits, Seen,
                           counts(Expanded, Generated0), Outcome)
        )
    ;   % expanded before
        take_forward(Queues0, _, Queues1),
        forward_search(Queues1, Seq0, Ctx, Limits, Seen, Counts0, Outcome)
    ).

%   The next node: from the preferred list while boosted, else from the
%   list whose turn it is (the other one when that is empty).
take_forward(queues(All0, Pref0, Boost0, BestH, Cut), Node, Queues) :-
    (   Boost0 > 0,
        get_from_heap(Pref0, _, Node0, Pref)
    ->  Boost is Boost0 - 1,
        Node = Node0,
        Queues = queues(All0, Pref, Boost, BestH, Cut)
    ;   Boost0 =:= 0,
        get_from_heap(All0, _, Node0, All)
    ->  Node = Node0,
        Queues = queues(All, Pref0, -1, BestH, Cut)
    ;   get_from_heap(Pref0, _, Node0, Pref)
    ->  Node = Node0,
        Queues = queues(All0, Pref, 0, BestH, Cut)
    ;   get_from_heap(All0, _, Node, All),
        Queues = queues(All, Pref0, 0, BestH, Cut)
    ).

boost_on_progress(H, queues(All, Pref, Boost0, BestH0, Cut),
                  queues(All, Pref, Boost, BestH, Cut)) :-
    (   BestH0 == inf
    ->  BestH = H,
        Boost = Boost0
    ;   H < BestH0
    ->  BestH = H,
        boost_expansions(B),
        Boost is max(Boost0, 0) + B
    ;   BestH = BestH0,
        Boost = Boost0
    ).

push_forward(S, G, Path, H, Layer1, Reached, Op, Queues0-Seq0-N0, Queues-Seq-N) :-
    Op = op(_, _, _, Add, Del, _),
    S1 is (S /\ \ Del) \/ Add,
    (   S1 =\= S,
        trie_insert(Reached, S1)
    ->  Seq is Seq0 + 1,
        N is N0 + 1,
        Key = H-Seq,
        Queues0 = queues(All0, Pref0, Boost, BestH, Cut),
        Node = fnode(S1, G, [Op|Path]),
        add_to_heap(All0, Key, Node, All),
        (   Add /\ Layer1 =\= 0
        ->  add_to_heap(Pref0, Key, Node, Pref)
        ;   Pref = Pref0
        ),
        Queues = queues(All, Pref, Boost, BestH, Cut)
    ;   Queues = Queues0,
        Seq = Seq0,
        N = N0
    ).

%   relaxed_plan(+Ops, +Goal, +S, -H, -Layer1, -Applicable) is semidet.
%
%   H is the number of actions of FF's relaxed plan from state S to the
%   goal set Goal, Layer1 the set of its goals of the first layer (what
%   the actions applicable in S should add: the helpful actions add one
%   of them), Applicable the operators applicable in S.  Fails when the
%   relaxation does not reach Goal.
%
%   The relaxed planning graph is built by counting (as FF does): each
%   operator's count of preconditions not yet reached goes down as they
%   are reached, and the operator is applied, once, in the layer where
%   it reaches 0 (the count is a fresh copy per call, changed in place
%   by nb_setarg/3: no trail).  Per call, the terms Level and Achiever (one argument
%   per atom, unbound until the atom is reached: its first layer and
%   the operator that first reached it) and a copy of Counts; the
%   relaxed plan takes, from each goal down, each atom's first
%   achiever, every operator once.

relaxed_plan(Ops, Goal, S, H, Layer1, Applicable) :-
    Ops = ops(Table, Triggers, Free, Counts0, NAtoms, GoalIs, GoalMarks),
    duplicate_term(Counts0, Counts),
    functor(Level, level, NAtoms),
    functor(Achiever, achiever, NAtoms),
    set_atoms(S, Level, StateIs),
    Missing is popcount(Goal /\ \ S),
    Graph = graph(Table, Triggers, Counts, Level, Achiever, GoalMarks),
    fire_operators(Free, Graph, 0, [], Next0, Missing, Missing1, [], Applicable0),
    reach_layer(StateIs, Graph, 0, Next0, Next, Missing1, Missing2, Applicable0, Applicable),
    relaxed_layers(Next, Graph, 1, Missing2),
    functor(Marks, marks, NAtoms),
    functor(Table, _, NOps),
    functor(Used, used, NOps),
    foldl(relaxed_support(Table, Level, Achiever, Marks, Used), GoalIs, 0-0, H-Layer1).

set_atoms(S, Level, Is) :-
    (   S =:= 0
    ->  Is = []
    ;   N is lsb(S),
        S1 is S /\ \ (1 << N),
        N1 is N + 1,
        arg(N1, Level, 0),
        Is = [N|Is1],
        set_atoms(S1, Level, Is1)
    ).

relaxed_layers(Current, Graph, L, Missing0) :-
    (   Missing0 =:= 0
    ->  true
    ;   Current \== [],
        reach_layer(Current, Graph, L, [], Next, Missing0, Missing, [], _),
        L1 is L + 1,
        relaxed_layers(Next, Graph, L1, Missing)
    ).

%   The atoms Current of layer L wake the operators they complete.
%   Past the first layer (whose operators are the state's applicable
%   ones, all wanted), the layer stops once every goal is reached.
reach_layer([], _, _, Next, Next, Missing, Missing, Ap, Ap).
reach_layer([N|Ns], Graph, L, Next0, Next, Missing0, Missing, Ap0, Ap) :-
    (   Missing0 == 0,
        L > 0
    ->  Next = Next0,
        Missing = 0,
        Ap = Ap0
    ;   Graph = graph(_, Triggers, Counts, _, _, _),
        N1 is N + 1,
        arg(N1, Triggers, Ids),
        complete_operators(Ids, Counts, Graph, L, Next0, Next1, Missing0, Missing1, Ap0, Ap1),
        reach_layer(Ns, Graph, L, Next1, Next, Missing1, Missing, Ap1, Ap)
    ).

complete_operators([], _, _, _, Next, Next, Missing, Missing, Ap, Ap).
complete_operators([Id|Ids], Counts, Graph, L, Next0, Next, Missing0, Missing, Ap0, Ap) :-
    arg(Id, Counts, C0),
    (   C0 == 1
    ->  nb_setarg(Id, Counts, 0),
        fire_operators([Id], Graph, L, Next0, Next1, Missing0, Missing1, Ap0, Ap1)
    ;   C is C0 - 1,
        nb_setarg(Id, Counts, C),
        Next1 = Next0,
        Missing1 = Missing0,
        Ap1 = Ap0
    ),
    complete_operators(Ids, Counts, Graph, L, Next1, Next, Missing1, Missing, Ap1, Ap).

%   Apply the operators Ids in layer L: their adds not reached yet are
%   reached in layer L+1, with them as achievers.
fire_operators([], _, _, Next, Next, Missing, Missing, Ap, Ap).
fire_operators([Id|Ids], Graph, L, Next0, Next, Missing0, Missing, Ap0, Ap) :-
    Graph = graph(Table, _, _, Level, Achiever, GoalMarks),
    arg(Id, Table, Op),
    Op = op(_, _, _, _, _, lists(_, AIs, _, _)),
    L1 is L + 1,
    reach_adds(AIs, Id, L1, Level, Achiever, GoalMarks, Next0, Next1, Missing0, Missing1),
    fire_operators(Ids, Graph, L, Next1, Next, Missing1, Missing, [Op|Ap0], Ap).

reach_adds([], _, _, _, _, _, Next, Next, Missing, Missing).
reach_adds([N|Ns], Id, L, Level, Achiever, GoalMarks, Next0, Next, Missing0, Missing) :-
    N1 is N + 1,
    arg(N1, Level, V),
    (   var(V)
    ->  V = L,
        arg(N1, Achiever, Id),
        Next1 = [N|Next0],
        (   arg(N1, GoalMarks, g)
        ->  Missing1 is Missing0 - 1
        ;   Missing1 = Missing0
        )
    ;   Next1 = Next0,
        Missing1 = Missing0
    ),
    reach_adds(Ns, Id, L, Level, Achiever, GoalMarks, Next1, Next, Missing1, Missing).

%   Atom N of the relaxed plan: nothing when it holds in the state or
%   was met before; else its achiever, counted once, and the achiever's
%   preconditions.  H-Layer1 as relaxed_plan/6's.
relaxed_support(Table, Level, Achiever, Marks, Used, N, H0-L0, H-L) :-
    N1 is N + 1,
    arg(N1, Level, V),
    arg(N1, Marks, M),
    (   ( V =:= 0 ; nonvar(M) )
    ->  H = H0,
        L = L0
    ;   M = marked,
        (   V =:= 1
        ->  L1 is L0 \/ (1 << N)
        ;   L1 = L0
        ),
        arg(N1, Achiever, Id),
        arg(Id, Used, U),
        (   nonvar(U)
        ->  H = H0,
            L = L1
        ;   U = used,
            H1 is H0 + 1,
            arg(Id, Table, op(_, _, _, _, _, lists(_, _, _, FIs))),
            foldl(relaxed_support(Table, Level, Achiever, Marks, Used), FIs, H1-L1, H-L)
        )
    ).

%   forward_plan(+Ctx, +Task, +Sequence, -Plan) is det.
%
%   Plan is the partial-order plan of the operators Sequence, applied in
%   order from the start state: each step K is linked to the step that
%   last added each of its preconditions (or start), and ordered after
%   it; after the last adder and the readers of an atom it deletes that
%   holds, after the deleters of one it deletes that does not, and
%   after the deleters of an atom it adds that does not hold.  No step
%   can then come between a link's ends and delete its atom, as POPF's
%   orderings ensure, while steps that do not interact stay unordered.

forward_plan(Ctx, ftask(_, _, _, Atoms, Numbers, Goals), Sequence, plan(As, Os, Ls, [], [])) :-
    ctx_start(Ctx, Start),
    assoc_to_values(Start, StateLists),
    append(StateLists, State),
    empty_assoc(Info0),
    foldl(start_holds(Numbers), State, Info0, Info1),
    foldl(forward_step(Atoms), Sequence, s(1, Info1, [], [], []), s(_, Info, As, Ls1, Pairs1)),
    foldl(finish_link(Numbers, Info), Goals, Ls1, Ls),
    orderings_in(As, [], Ord0),
    foldl(add_ordering, Pairs1, Ord0, Ord),
    orderings_out(Ord, Os).

start_holds(Numbers, A, I0, I) :-
    get_assoc(A, Numbers, N),
    put_assoc(N, I0, f(start, [], [], true), I).

finish_link(Numbers, Info, G, Ls, [cl(From, G, finish)|Ls]) :-
    get_assoc(G, Numbers, N),
    get_assoc(N, Info, f(From, _, _, true)).

add_ordering(X < Y, Ord0, Ord) :-
    add_order(X, Y, Ord0, Ord).

forward_step(Atoms, op(_, A, _, _, _, lists(PIs, AIs, DIs, _)), s(K, I0, As, Ls0, Os0),
             s(K1, I, [act(K, A)|As], Ls, Os)) :-
    K1 is K + 1,
    foldl(read_atom(Atoms, K), PIs, I0-(Ls0-Os0), I1-(Ls-Os1)),
    foldl(delete_atom(K), DIs, I1-Os1, I2-Os2),
    foldl(add_atom(K), AIs, I2-Os2, I-Os).

read_atom(Atoms, K, N, I0-(Ls0-Os0), I-([cl(From, P, K)|Ls0]-Os)) :-
    get_assoc(N, I0, f(From, Readers, Deleters, true)),
    N1 is N + 1,
    arg(N1, Atoms, P),
    after([From], K, Os0, Os),
    put_assoc(N, I0, f(From, [K|Readers], Deleters, true), I).

delete_atom(K, N, I0-Os0, I-Os) :-
    (   get_assoc(N, I0, f(From, Readers, Deleters, True))
    ->  true
    ;   From = none, Readers = [], Deleters = [], True = false
    ),
    (   True == true
    ->  after([From|Readers], K, Os0, Os),
        put_assoc(N, I0, f(none, [], [K], false), I)
    ;   after(Deleters, K, Os0, Os),
        put_assoc(N, I0, f(none, [], [K|Deleters], false), I)
    ).

add_atom(K, N, I0-Os0, I-Os) :-
    (   get_assoc(N, I0, f(_, _, Deleters, True))
    ->  true
    ;   Deleters = [], True = false
    ),
    (   True == true
    ->  I = I0,
        Os = Os0
    ;   after(Deleters, K, Os0, Os),
        put_assoc(N, I0, f(K, [], [], true), I)
    ).

%   Orderings X < K for the steps X among Steps (start, K itself and
%   none need none).
after([], _, Os, Os).
after([X|Xs], K, Os0, Os) :-
    (   integer(X),
        X \== K
    ->  Os1 = [X < K|Os0]
    ;   Os1 = Os0
    ),
    after(Xs, K, Os1, Os).
