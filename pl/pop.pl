:- module(pop,
          [ plan/4,                     % +Domain, +State, +Goals, -Plan
            plan/5,                     % +Domain, +State, +Goals, -Plan, +Options
            pop_search/5,               % +Domain, +State, +Plan0, -Result, +Options
            initial_plan/2,             % +Goals, -Plan
            plan_steps/2,               % +Plan, -Actions
            plan_actions/2,             % +Plan, -Steps
            condition_kind/3,           % +Domain, +Condition, -Kind
            complete_plan/2,            % +Domain, +Plan
            op(1150, xfx, <-),
            op(1150, xfx, <<)
          ]).
:- use_module(library(apply), [foldl/4, include/3, exclude/3, maplist/3]).
:- use_module(library(lists), [member/2, append/2, append/3, max_list/2, select/3, nth1/3, nth1/4, reverse/2, clumped/2]).
:- use_module(library(assoc), [empty_assoc/1, get_assoc/3, put_assoc/4, map_assoc/3, assoc_to_keys/2, assoc_to_values/2, list_to_assoc/2]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(heaps), [empty_heap/1, add_to_heap/4, get_from_heap/4, heap_size/2]).
:- use_module(library(nb_set), [empty_nb_set/1, add_nb_set/3]).
:- use_module(library(ordsets), [ord_union/3, list_to_ord_set/2]).
:- use_module(library(pairs), [pairs_values/2, group_pairs_by_key/2]).
:- use_module(library(option), [option/3]).
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2]).
:- use_module(library(debug), [debug/3]).
:- use_module(library(yall), [(>>)/2, (>>)/3, (>>)/4, (>>)/5]).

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

Best-first (A*) over partial plans, f = number of steps + h, h the
additive heuristic (h_add, VHPOP's ADD) of the open fluent conditions:
the cost of a ground atom is the h_add cost of reaching it from State in
the delete relaxation, computed once per planning call by a Dijkstra pass
over the ground actions the reachable atoms enable; an open condition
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
  - `portfolio([Strategy, ...])`: several strategies (each a list of the
    options above, on top of the others) take turns, each until it has
    generated `slice(N)` more plans (default 2000), resumed where it
    stopped, the node budget shared; the first
    plan found wins and one strategy exhausting its space (each is
    complete within DB) proves there is none.  bin/cpop plan uses
    `portfolio([[heuristic(addr), flaw_order(zlifo)], []])` for PDDL.
*/

:- meta_predicate
    plan(:, +, +, -),
    plan(:, +, +, -, +),
    pop_search(:, +, +, -, +).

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
%     - weight(+W): f = steps + W*h, W a number >= 1 (default 1);
%     - heuristic(+H): `add` (default) or `addr`;
%     - flaw_order(+F): `lcfr` (default) or `zlifo`;
%     - portfolio(+Strategies): a non-empty list of option lists
%       (weight, heuristic, flaw_order) searched in turns;
%     - slice(+N): a turn of the portfolio lasts until its strategy
%       has generated N more partial plans (default 2000).
%
%   See "Search" in the module header.
%
%   @error existence_error(module, Domain) if Domain is not loaded.
%   @error type_error(nonneg, DB) if DB is not a non-negative integer.
%   @error domain_error(non_negative_seconds, T) for a negative time limit.
%   @error domain_error(weight_of_at_least_1, W), domain_error(heuristic, H),
%   domain_error(flaw_order, F) or domain_error(non_empty_portfolio, [])
%   for a bad strategy option; type_error(number, W) for a weight that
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

pop_search(Domain0, State, Plan0, Result, Options) :-
    strip_module(Domain0, _, Domain),
    must_be(list, State),
    must_be(list, Options),
    option(depth(DB), Options, 30),
    must_be(nonneg, DB),
    option(time_limit(TimeLimit), Options, inf),
    option(max_nodes(MaxNodes), Options, inf),
    must_be(plan, Plan0),
    get_time(T0),
    make_context(Domain, State, Plan0, Ctx),
    (   TimeLimit == inf
    ->  Deadline = inf
    ;   must_be(number, TimeLimit),
        (   TimeLimit >= 0
        ->  true
        ;   domain_error(non_negative_seconds, TimeLimit)
        ),
        Deadline is T0 + TimeLimit
    ),
    (   MaxNodes == inf
    ->  true
    ;   must_be(nonneg, MaxNodes)
    ),
    Limits = limits(DB, Deadline, MaxNodes, inf),
    findall(Node, root_node(Ctx, Plan0, DB, Node), Roots),
    option(portfolio(Strategies), Options, [[]]),
    must_be(list(list), Strategies),
    (   Strategies == []
    ->  domain_error(non_empty_portfolio, Strategies)
    ;   true
    ),
    maplist(start_run(Ctx, Roots, Options), Strategies, Runs),
    (   Runs = [run(Cfg, Heap, Seq, Seen, Counts)]
    ->  search(Heap, Seq, Ctx, Cfg, Limits, Seen, Counts, Outcome0),
        (   Outcome0 = paused(_, _, Counts1)
        ->  Outcome = none(max_nodes, Counts1)
        ;   Outcome = Outcome0
        )
    ;   option(slice(Slice), Options, 2000),
        must_be(positive_integer, Slice),
        portfolio(Runs, Ctx, Slice, Limits, Outcome)
    ),
    get_time(T1),
    Seconds is T1 - T0,
    outcome_result(Outcome, Seconds, Result).

%   run(Cfg, Heap, Seq, Seen, Counts): one strategy's search, its open
%   list holding the roots.  Each strategy has its own set of plans
%   seen: a plan one strategy has queued is not thereby done for another.
start_run(Ctx, Roots, Options, Strategy, run(Cfg, Heap, Seq, Seen, counts(0, NRoots))) :-
    append(Strategy, Options, StrategyOptions),
    search_config(StrategyOptions, Cfg),
    empty_heap(Heap0),
    empty_nb_set(Seen),
    foldl(push_node(Ctx, Cfg, Seen), Roots, Heap0-0, Heap-Seq),
    length(Roots, NRoots).

%   Several strategies searched in turn, each until it has generated
%   Slice more plans (the work of an expansion is in its children, and
%   strategies differ in children per expansion tenfold), resumed where
%   it stopped, until one finds a plan or proves there is none (every
%   strategy is complete within the depth bound, so one exhausting its
%   space is a proof), the deadline passes or the expansion budget,
%   shared by all, is spent.  Counts are totals over all.
portfolio([Run|Runs], Ctx, Slice, limits(DB, Deadline, MaxNodes, _), Outcome) :-
    Run = run(Cfg, Heap, Seq, Seen, Counts),
    Counts = counts(E0, G0),
    runs_counts([Run|Runs], counts(Total, _)),
    (   MaxNodes == inf
    ->  End = inf
    ;   End is E0 + MaxNodes - Total
    ),
    GenEnd is G0 + Slice,
    search(Heap, Seq, Ctx, Cfg, limits(DB, Deadline, End, GenEnd), Seen, Counts, Out),
    (   Out = paused(Heap1, Seq1, Counts1)
    ->  append(Runs, [run(Cfg, Heap1, Seq1, Seen, Counts1)], Runs1),
        runs_counts(Runs1, Totals),
        Totals = counts(Total1, _),
        (   MaxNodes \== inf,
            Total1 >= MaxNodes
        ->  Outcome = none(max_nodes, Totals)
        ;   portfolio(Runs1, Ctx, Slice, limits(DB, Deadline, MaxNodes, inf), Outcome)
        )
    ;   Out =.. [Kind, What, Counts1],
        runs_counts([run(_, _, _, _, Counts1)|Runs], Totals),
        Outcome =.. [Kind, What, Totals]
    ).

runs_counts(Runs, counts(E, G)) :-
    foldl([run(_, _, _, _, counts(E1, G1)), E0-G0, E2-G2]>>( E2 is E0 + E1,
                                                             G2 is G0 + G1
                                                           ),
          Runs, 0-0, E-G).

%   cfg(Weight, Heuristic, FlawOrder) from the options, checked.
search_config(Options, cfg(W, Heur, Flaw)) :-
    option(weight(W), Options, 1),
    must_be(number, W),
    (   W >= 1
    ->  true
    ;   domain_error(weight_of_at_least_1, W)
    ),
    option(heuristic(Heur), Options, add),
    one_of(Heur, [add, addr], heuristic),
    option(flaw_order(Flaw), Options, lcfr),
    one_of(Flaw, [lcfr, zlifo], flaw_order).

one_of(X, Xs, What) :-
    (   memberchk(X, Xs)
    ->  true
    ;   domain_error(What, X)
    ).

outcome_result(found(Plan, counts(E, G)), S, plan(Plan, stats(E, G, S))).
outcome_result(none(Why, counts(E, G)), S, no_plan(Why, stats(E, G, S))).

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
    Plan = plan(_, _, _, [], DC),
    check_constraints(DC, _),
    all_threats(ctx(Domain, _, _, _, _), Plan, []).

%!  condition_kind(+Domain, +Condition, -Kind) is det.
%
%   Kind is how the planner treats Condition in Domain: `inequality`,
%   `static`, `derived`, `fluent` or `test` (see the module header).
%   Classifies against Domain alone (no state atoms).
%
%   @error domain_error(fluent, Condition) for none of these.

condition_kind(Domain, Condition, Kind) :-
    domain_kinds(Domain, [], Kinds),
    classify(ctx(Domain, Kinds, _, _, _), Condition, Kind).

                 /*******************************
                 *           CONTEXT            *
                 *******************************/

%   ctx(Domain, Kinds, StartIndex, Heuristic, Memo)
%   Everything fixed for one planning call: the condition kinds by
%   predicate, the start atoms by predicate, the h_add costs and the
%   memo of static-relation solutions.

make_context(Domain, State, Plan0, Ctx) :-
    check_domain(Domain),
    must_be(list(callable), State),
    domain_kinds(Domain, State, Kinds),
    Ctx = ctx(Domain, Kinds, Start, H, Memo),
    trie_new(Memo),
    index_atoms(State, Start),
    check_agenda(Ctx, Plan0),
    relaxed_costs(Ctx, State, H).

ctx_domain(ctx(D, _, _, _, _), D).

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
           )),
    % every action that adds something must have preconditions
    forall(clause(Domain:achieves(A, _), _),
           must_have_preconditions(Domain, A)).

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
    arg(1, Ctx, Domain),
    arg(2, Ctx, Kinds),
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

start_atom(ctx(_, _, Start, _, _), P, Atom) :-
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
    arg(5, Ctx, Memo),
    (   trie_lookup(Memo, Goal, Sols0)
    ->  Sols = Sols0
    ;   findall(Goal, prove_static(Ctx, Goal), Sols),
        trie_insert(Memo, Goal, Sols)
    ).

prove_static(Ctx, Goal) :-
    ctx_domain(Ctx, Domain),
    (   current_predicate(Domain:(<<)/2),
        \+ \+ clause(Domain:(Goal << _), _)
    ->  Domain:(Goal << Body),
        prove_body(Ctx, Body)
    ;   Domain:Goal
    ).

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
        arg(2, Ctx, Kinds),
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

%!  relaxed_costs(+Ctx, +State, -H) is det.
%
%   H = h(Costs, ByPI): the h_add cost of every atom reachable from State
%   when deletes are ignored (Costs, ground atom -> cost) and, for each
%   predicate, its atoms cheapest first (ByPI).  A generalised Dijkstra:
%   an atom's cost is final when it leaves the queue; an action instance
%   is formed when its last precondition becomes final, costs 1 + the sum
%   of its preconditions' costs, and offers that cost to its effects.

relaxed_costs(Ctx, State, h(Costs, ByPI, Actions, Achievers)) :-
    findall(Schema, action_schema(Ctx, Schema), Schemas),
    schema_triggers(Schemas, Triggers),
    empty_heap(Q0),
    foldl(queue_atom(0), State, Q0, Q1),
    empty_assoc(E),
    foldl(free_action(Ctx), Schemas, Q1-E, Q2-Done0),
    dijkstra(Q2, Ctx, Triggers, E, E, Done0, Costs, ByPI0, Done),
    % atoms became final cheapest first and were pushed on the front
    map_assoc(reverse, ByPI0, ByPI),
    assoc_to_keys(Done, Instances),
    index_instances(Instances, Actions),
    assoc_to_values(Done, Effects),
    achiever_counts(Effects, Achievers).

%   Actions: the ground instances by predicate (key PI) and by predicate,
%   argument position and ground argument value (key PI-I-V), each list
%   with its length, so a step is matched against the fewest candidates.
index_instances(Instances, Actions) :-
    findall(Key-A, ( member(A, Instances),
                     instance_key(A, Key)
                   ),
            Pairs),
    msort(Pairs, Sorted),
    group_pairs_by_key(Sorted, Groups),
    findall(Key-(Len-As), ( member(Key-As, Groups),
                            length(As, Len)
                          ),
            Entries),
    list_to_assoc(Entries, Actions).

instance_key(A, PI) :-
    pi_of(A, PI).
instance_key(A, PI-I-V) :-
    compound(A),
    pi_of(A, PI),
    arg(I, A, V),
    ground(V).

%   The candidate instances for A: the shortest list among its keys.
instance_candidates(Actions, A, Candidates) :-
    pi_of(A, PI),
    get_assoc(PI, Actions, Len0-All),
    findall(0-Key, ( compound(A),
                     arg(I, A, V),
                     ground(V),
                     Key = PI-I-V
                   ),
            Keys),
    foldl(shorter_candidates(Actions), Keys, Len0-All, _-Candidates).

shorter_candidates(Actions, _-Key, Len0-C0, Len-C) :-
    (   get_assoc(Key, Actions, Len1-C1)
    ->  (   Len1 < Len0
        ->  Len-C = Len1-C1
        ;   Len-C = Len0-C0
        )
    ;   Len-C = 0-[]
    ).

%   Achievers: ground atom -> how many reachable ground actions add it,
%   from the effects of each instance (the values of Done).
achiever_counts(Effects, Achievers) :-
    append(Effects, Es),
    msort(Es, Sorted),
    clumped(Sorted, Counts),
    list_to_assoc(Counts, Achievers).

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

%   Triggers: predicate -> list of t(Schema, Position) for every fluent
%   precondition, so a newly final atom wakes only the schemas it can
%   take part in.
schema_triggers(Schemas, Triggers) :-
    findall(PI-t(S, I),
            ( member(S, Schemas),
              S = schema(_, Fs, _),
              nth1(I, Fs, F),
              pi_of(F, PI)
            ),
            Pairs),
    empty_assoc(E),
    foldl([PI-T, A0, A]>>( get_assoc(PI, A0, Ts)
                          -> put_assoc(PI, A0, [T|Ts], A)
                          ;  put_assoc(PI, A0, [T], A)
                          ),
          Pairs, E, Triggers).

free_action(Ctx, schema(A0, Fs0, Ks0), Q0-Done0, Q-Done) :-
    (   Fs0 == []
    ->  findall(A-1, ( copy_term(A0-Ks0, A-Ks),
                       relaxed_checks(Ctx, Ks)
                     ),
                Instances),
        foldl(offer_instance(Ctx), Instances, Q0-Done0, Q-Done)
    ;   Q = Q0,
        Done = Done0
    ).

dijkstra(Q0, Ctx, Triggers, Costs0, ByPI0, Done0, Costs, ByPI, Done) :-
    (   get_from_heap(Q0, C, Atom, Q1)
    ->  (   get_assoc(Atom, Costs0, _)
        ->  dijkstra(Q1, Ctx, Triggers, Costs0, ByPI0, Done0, Costs, ByPI, Done)
        ;   put_assoc(Atom, Costs0, C, Costs1),
            index_cost(Atom, C, ByPI0, ByPI1),
            pi_of(Atom, PI),
            (   get_assoc(PI, Triggers, Ts)
            ->  findall(I, woken_instance(Ctx, Ts, Atom, ByPI1, I),
                        Instances)
            ;   Instances = []
            ),
            foldl(offer_instance(Ctx), Instances, Q1-Done0, Q2-Done1),
            dijkstra(Q2, Ctx, Triggers, Costs1, ByPI1, Done1, Costs, ByPI, Done)
        )
    ;   Costs = Costs0,
        ByPI = ByPI0,
        Done = Done0
    ).

index_cost(Atom, C, ByPI0, ByPI) :-
    pi_of(Atom, PI),
    (   get_assoc(PI, ByPI0, L)
    ->  put_assoc(PI, ByPI0, [Atom-C|L], ByPI)
    ;   put_assoc(PI, ByPI0, [Atom-C], ByPI)
    ).

woken_instance(Ctx, Ts, Atom, ByPI, A-Cost) :-
    member(t(S0, I), Ts),
    copy_term(S0, schema(A, Fs, Ks)),
    nth1(I, Fs, Atom),
    foldl(final_precondition(ByPI), Fs, 0, Sum),
    relaxed_checks(Ctx, Ks),
    ground(A),
    Cost is Sum + 1.

final_precondition(ByPI, F, S0, S) :-
    pi_of(F, PI),
    get_assoc(PI, ByPI, L),
    member(F-C, L),
    S is S0 + C.

%   In the relaxation a check that cannot be decided yet is assumed true.
relaxed_checks(_, []).
relaxed_checks(Ctx, [Kind-C|Ks]) :-
    (   Kind == inequality
    ->  C = (X \= Y),
        X \== Y,
        relaxed_checks(Ctx, Ks)
    ;   condition_solutions(Ctx, Kind, C, Count, Sols),
        (   Count == inf
        ->  relaxed_checks(Ctx, Ks)
        ;   member(C, Sols),
            relaxed_checks(Ctx, Ks)
        )
    ).

offer_instance(Ctx, A-Cost, Q0-Done0, Q-Done) :-
    (   get_assoc(A, Done0, _)
    ->  Q = Q0,
        Done = Done0
    ;   ctx_domain(Ctx, Domain),
        findall(E, ( Domain:achieves(A, E), ground(E) ), Es),
        put_assoc(A, Done0, Es, Done),
        foldl(queue_atom(Cost), Es, Q0, Q)
    ).

queue_atom(Cost, Atom, Q0, Q) :-
    add_to_heap(Q0, Cost, Atom, Q).

%!  fluent_cost(+Ctx, +P, -Cost) is det.
%
%   h_add cost of the open condition P; inf when no reachable atom
%   unifies with it.

fluent_cost(ctx(_, _, _, h(Costs, ByPI, _, _), _), P, Cost) :-
    (   ground(P)
    ->  (   get_assoc(P, Costs, Cost0)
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

%!  plan_h(+Ctx, +Plan, -H) is semidet.
%
%   The heuristic estimate of Plan's open conditions; fails if one of
%   them cannot be reached.  The conditions of a step whose action still
%   has variables are costed together, as the cheapest of the step's
%   reachable ground instances: a lifted condition alone (`clear(X)`)
%   would cost as little as its cheapest instance anywhere, and a plan
%   of lifted steps would look almost done.  A lifted step with no
%   reachable instance fails the plan.

plan_h(Ctx, Heur, Plan, H) :-
    Plan = plan(As, _, _, Agenda0, _),
    (   Heur == addr
    ->  exclude(reusable(Ctx, Plan), Agenda0, Agenda)
    ;   Agenda = Agenda0
    ),
    foldl(step_goals_cost(Ctx, Agenda), As, 0, H1),
    include(goal_of_ground_step(As), Agenda, Direct),
    goals_cost(Ctx, Direct, H2),
    H is H1 + H2.

%   ADDR: an open fluent condition that an existing step can supply
%   costs nothing.
reusable(Ctx, Plan, goal(P, N)) :-
    classify(Ctx, P, fluent),
    Plan = plan(As, Os, _, _, _),
    ctx_domain(Ctx, Domain),
    member(act(M, A), As),
    M \== N,
    \+ \+ ( Domain:achieves(A, E), E = P ),
    \+ before(N, M, Os),
    !.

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
    arg(5, Ctx, Memo),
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

ground_instance(ctx(_, _, _, h(_, _, Actions, _), _), A) :-
    instance_candidates(Actions, A, Instances),
    member(A, Instances).

goals_cost(Ctx, Goals, H) :-
    foldl(goal_cost(Ctx), Goals, 0, H).

goal_cost(Ctx, goal(P, _), H0, H) :-
    classify(Ctx, P, Kind),
    (   Kind == fluent
    ->  fluent_cost(Ctx, P, C),
        C \== inf,
        H is H0 + C
    ;   H = H0
    ).

                 /*******************************
                 *           SEARCH             *
                 *******************************/

%   node(Plan, Threats): Threats the threat(Step, Link) pairs found so
%   far and not yet known to be resolved.

root_node(Ctx, Plan0, DB, node(Plan, Threats)) :-
    Plan0 = plan(As, Os, Ls, Agenda0, DC0),
    check_constraints(DC0, DC1),
    normalise_agenda(Ctx, Agenda0, DC1, Agenda1, DC2),
    propagate(Ctx, plan(As, Os, Ls, Agenda1, DC2), Plan),
    length(As, NA),
    NA =< DB,
    all_threats(Ctx, Plan, Threats).

%   Re-classify an agenda given from outside: derived goals are expanded
%   and inequalities move to the constraints.
normalise_agenda(_, [], DC, [], DC).
normalise_agenda(Ctx, [goal(C, N)|Gs], DC0, Agenda, DC) :-
    add_conditions(Ctx, [C], N, Agenda1, DC0, DC1),
    normalise_agenda(Ctx, Gs, DC1, Agenda2, DC),
    append(Agenda1, Agenda2, Agenda).

push_node(Ctx, cfg(W, Heur, _), Seen, Node, Heap0-Seq0, Heap-Seq) :-
    Node = node(Plan, _),
    variant_sha1(Plan, Key),
    add_nb_set(Key, Seen, New),
    (   New == true,
        plan_h(Ctx, Heur, Plan, H)
    ->  Plan = plan(As, _, _, _, _),
        length(As, G),
        F is G + W*H,
        Seq is Seq0 + 1,
        Tie is -Seq,
        add_to_heap(Heap0, p(F, H, Tie), Node, Heap)
    ;   Heap = Heap0,
        Seq = Seq0
    ).

search(Heap0, Seq0, Ctx, Cfg, Limits, Seen, Counts0, Outcome) :-
    Limits = limits(DB, Deadline, MaxNodes, MaxGenerated),
    Counts0 = counts(Expanded0, Generated0),
    (   heap_size(Heap0, 0)
    ->  Outcome = none(exhausted, Counts0)
    ;   MaxNodes \== inf,
        Expanded0 >= MaxNodes
    ->  Outcome = paused(Heap0, Seq0, Counts0)
    ;   MaxGenerated \== inf,
        Generated0 >= MaxGenerated
    ->  Outcome = paused(Heap0, Seq0, Counts0)
    ;   Deadline \== inf,
        get_time(Now),
        Now > Deadline
    ->  Outcome = none(time_limit, Counts0)
    ;   get_from_heap(Heap0, _, Node, Heap1),
        Node = node(Plan, Threats0),
        live_threats(Plan, Ctx, Threats0, Threats),
        Expanded is Expanded0 + 1,
        (   Threats == [],
            Plan = plan(_, _, _, [], _)
        ->  Outcome = found(Plan, counts(Expanded, Generated0))
        ;   findall(Child, refine(Ctx, DB, Cfg, node(Plan, Threats), Child), Children),
            length(Children, NC),
            Generated is Generated0 + NC,
            debug(cpop(search), 'expanded ~d: ~p, ~d children',
                  [Expanded, Plan, NC]),
            foldl(push_node(Ctx, Cfg, Seen), Children, Heap1-Seq0, Heap2-Seq),
            search(Heap2, Seq, Ctx, Cfg, Limits, Seen,
                   counts(Expanded, Generated), Outcome)
        )
    ).

live_threats(Plan, Ctx, Threats0, Threats) :-
    include(is_threat(Ctx, Plan), Threats0, Threats).

                 /*******************************
                 *         REFINEMENT           *
                 *******************************/

%!  refine(+Ctx, +DB, +Node, -Child) is nondet.
%
%   Child resolves one flaw of Node: its first threat if it has one,
%   else its least-cost open condition.

refine(Ctx, _DB, _Cfg, node(Plan0, [threat(S, Link)|Threats0]), node(Plan, Threats0)) :-
    !,
    resolve_threat(Ctx, S, Link, Plan0, Plan1),
    propagate(Ctx, Plan1, Plan).
refine(Ctx, DB, cfg(_, _, Flaw), node(Plan0, Threats0), node(Plan, Threats)) :-
    Plan0 = plan(As, Os, Ls, Agenda0, DC),
    select_flaw(Flaw, Ctx, Plan0, Agenda0, Goal, Kind, Agenda1),
    resolve_goal(Kind, Ctx, DB, Goal, plan(As, Os, Ls, Agenda1, DC), Plan1, New),
    propagate(Ctx, Plan1, Plan),
    new_threats(Ctx, New, Plan, Threats1),
    append(Threats1, Threats0, Threats).

select_flaw(Flaw, Ctx, Plan, Agenda0, Goal, Kind, Agenda) :-
    findall(Cost-I, ( nth1(I, Agenda0, goal(C, N)),
                      flaw_cost(Ctx, Plan, C, N, Cost)
                    ),
            Costs),
    flaw_index(Flaw, Costs, Agenda0, I),
    nth1(I, Agenda0, Goal, Agenda),
    Goal = goal(C, _),
    classify(Ctx, C, Kind).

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
    foldl([C-J, B0-K0, B-K]>>( cost_less(C, B0)
                              -> B = C, K = J
                              ;  B = B0, K = K0
                              ),
          Cs, C0-I0, _-I).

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
flaw_cost(Ctx, Plan, C, N, Cost) :-
    classify(Ctx, C, Kind),
    (   Kind == fluent
    ->  aggregate_all(count, achiever(Ctx, Plan, C, N), Links),
        new_step_count(Ctx, C, Steps),
        Cost is Links + Steps
    ;   condition_solutions(Ctx, Kind, C, Cost, _)
    ).

new_step_count(ctx(_, _, _, h(_, ByPI, _, Achievers), _), P, Count) :-
    (   ground(P)
    ->  (   get_assoc(P, Achievers, Count0)
        ->  Count = Count0
        ;   Count = 0
        )
    ;   pi_of(P, PI),
        get_assoc(PI, ByPI, Atoms)
    ->  aggregate_all(sum(K), ( member(A-_, Atoms),
                                \+ A \= P,
                                get_assoc(A, Achievers, K)
                              ),
                      Count)
    ;   Count = 0
    ).

%   The links that could support open condition P of step N, without
%   binding P.
achiever(Ctx, _, P, _) :-
    start_atom(Ctx, P, Atom),
    \+ Atom \= P.
achiever(Ctx, plan(As, Os, _, _, _), P, N) :-
    ctx_domain(Ctx, Domain),
    member(act(M, A), As),
    M \== N,
    \+ \+ ( Domain:achieves(A, E), E = P ),
    \+ before(N, M, Os).

%!  resolve_goal(+Kind, +Ctx, +DB, +Goal, +Plan0, -Plan, -New) is nondet.
%
%   New says what the refinement added, for threat detection:
%   link(Link), step(Step, Link) or nothing.

resolve_goal(fluent, Ctx, DB, goal(P, N), Plan0, Plan, New) :-
    Plan0 = plan(As0, Os0, Ls0, Agenda0, DC0),
    (   % a new step
        length(As0, NSteps),
        NSteps < DB,
        next_index(As0, K),
        ctx_domain(Ctx, Domain),
        Domain:achieves(A, P),
        step_preconditions(Domain, A, Ps),
        add_order(K, N, Os0, Os),
        Link = cl(K, P, N),
        add_conditions(Ctx, Ps, K, Agenda1, DC0, DC),
        append(Agenda1, Agenda0, Agenda),
        Plan = plan([act(K, A)|As0], Os, [Link|Ls0], Agenda, DC),
        New = step(K, Link)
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
    (   As == []
    ->  K = 1
    ;   maplist([act(I, _), I]>>true, As, Is),
        max_list(Is, Max),
        K is Max + 1
    ).

step_preconditions(Domain, A, Ps) :-
    must_have_preconditions(Domain, A),
    Domain:preconditions(A, Ps).

must_have_preconditions(Domain, A) :-
    (   \+ \+ clause(Domain:preconditions(A, _), _)
    ->  true
    ;   existence_error(preconditions, Domain:A)
    ).

%!  add_conditions(+Ctx, +Conditions, +N, -Agenda, +DC0, -DC) is nondet.
%
%   Agenda holds the goals of step N for Conditions; derived relations
%   are expanded (one clause per solution), inequalities join the
%   constraints.

add_conditions(_, [], _, [], DC, DC).
add_conditions(Ctx, [C|Cs], N, Agenda, DC0, DC) :-
    classify(Ctx, C, Kind),
    (   Kind == inequality
    ->  add_constraint(C, DC0, DC1),
        add_conditions(Ctx, Cs, N, Agenda, DC1, DC)
    ;   Kind == derived
    ->  ctx_domain(Ctx, Domain),
        Domain:(C <- Body),
        body_conditions(Body, Bs),
        append(Bs, Cs, Cs1),
        add_conditions(Ctx, Cs1, N, Agenda, DC0, DC)
    ;   Agenda = [goal(C, N)|Agenda1],
        add_conditions(Ctx, Cs, N, Agenda1, DC0, DC)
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

%!  propagate(+Ctx, +Plan0, -Plan) is nondet.
%
%   Check the constraints, then prove every waiting static relation or
%   test that has few enough solutions, branching on them, until none is
%   left that is cheap.

propagate(Ctx, plan(As, Os, Ls, Agenda0, DC0), Plan) :-
    check_constraints(DC0, DC1),
    eager_solutions_limit(Limit),
    (   select(goal(C, _), Agenda0, Agenda1),
        classify(Ctx, C, Kind),
        Kind \== fluent,
        condition_solutions(Ctx, Kind, C, Count, Sols),
        Count \== inf,
        Count =< Limit
    ->  member(C, Sols),
        propagate(Ctx, plan(As, Os, Ls, Agenda1, DC1), Plan)
    ;   member(act(_, A), As),
        \+ ground(A),
        step_instances(Ctx, A, DC1, Limit, Instances),
        \+ forall(member(I, Instances), I =@= A)
    ->  member(A, Instances),
        propagate(Ctx, plan(As, Os, Ls, Agenda0, DC1), Plan)
    ;   Plan = plan(As, Os, Ls, Agenda0, DC1)
    ).

%   The reachable ground instances of a step's action that respect the
%   constraints, when there are at most Limit of them; fails otherwise.
%   A step with few of them is grounded at once, so its open conditions
%   are costed exactly and never need separation.  The enumeration stops
%   at the first instance past Limit: most lifted steps have many.
%   They depend only on the variant of A and its constraints, so they
%   are memoised in the context's trie (`many` past Limit).
step_instances(Ctx, A, DC, Limit, Instances) :-
    Ctx = ctx(_, _, _, h(_, _, Actions, _), Memo),
    term_variables(A, Vs),
    include(constrains(Vs), DC, Relevant),
    Key = '$pop_step_instances'(A, Relevant),
    (   trie_lookup(Memo, Key, Found0)
    ->  Found = Found0
    ;   instance_candidates(Actions, A, Candidates),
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

%!  before(+A, +B, +Os) is semidet.
%
%   A necessarily precedes B.  Os and the step indices are ground, so
%   memberchk/2 (in C) finds A < B exactly as ord_memberchk/2 would, and
%   faster on orderings of the size plans have.

before(A, B, Os) :-
    (   A == start
    ->  B \== start
    ;   B == finish
    ->  A \== finish
    ;   memberchk(A < B, Os)
    ).

%!  add_order(+A, +B, +Os0, -Os) is semidet.
%
%   Os is Os0 with A before B, transitively closed; fails on a cycle.

add_order(A, B, Os0, Os) :-
    (   A == B
    ->  fail
    ;   ( B == start ; A == finish )
    ->  fail
    ;   ( A == start ; B == finish )
    ->  Os = Os0
    ;   memberchk(A < B, Os0)
    ->  Os = Os0
    ;   memberchk(B < A, Os0)
    ->  fail
    ;   findall(P, member(P < A, Os0), Ps),
        findall(S, member(B < S, Os0), Ss),
        findall(X < Y, ( member(X, [A|Ps]), member(Y, [B|Ss]) ), New0),
        list_to_ord_set(New0, New),
        ord_union(Os0, New, Os)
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

new_threats(_, nothing, _, []).
new_threats(Ctx, link(L), Plan, Threats) :-
    findall(T, link_threat(Ctx, Plan, L, T), Threats).
new_threats(Ctx, step(K, L), Plan, Threats) :-
    findall(T, link_threat(Ctx, Plan, L, T), Threats1),
    Plan = plan(_, _, Ls, _, _),
    findall(threat(K, L1), ( member(L1, Ls),
                             is_threat(Ctx, Plan, threat(K, L1))
                           ),
            Threats2),
    append(Threats1, Threats2, Threats).

link_threat(Ctx, Plan, L, threat(S, L)) :-
    Plan = plan(As, _, _, _, _),
    member(act(S, _), As),
    is_threat(Ctx, Plan, threat(S, L)).

%   S threatens the link if it may come between its ends and deletes
%   something that unifies with the link's fluent.
%   The delete is checked first: it rules out most pairs, and cheaper
%   than the orderings.
is_threat(Ctx, plan(As, Os, _, _, _), threat(S, cl(A, P, B))) :-
    S \== A,
    S \== B,
    memberchk_step(S, As, Act),
    ctx_domain(Ctx, Domain),
    current_predicate(Domain:deletes/2),
    \+ \+ ( Domain:deletes(Act, Q),
            Q = P
          ),
    possibly_between(S, A, B, Os).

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
