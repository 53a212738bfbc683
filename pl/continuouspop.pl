:- module(continuouspop,
          [ continuouspop_init/2,       % +Domain, +Options
            continuouspop/2,            % +Plan, +DepthBound
            remove_flaw/4,              % +Plan0, +DepthBound, -Plan, -Action
            remove_flaw/5,              % +Plan0, +DepthBound, -Plan, -Action, -Outcome
            continuouspop_cycle/8,      % +Percepts, +Context, +Plan0, +DB, -Plan, -Action, -Outcome, -How
            update_effects/1,           % +Percepts
            add_goals/1,                % +Goals
            holds/2,                    % ?Fluent, ?Time
            empty_plan/1,               % -Plan
            add_new_goals/2,            % +Plan0, -Plan
            remove_unsupported_links/2, % +Plan0, -Plan
            remove_redundant_actions/2, % +Plan0, -Plan
            solve_open_preconditions/3, % +Plan0, +DepthBound, -Plan
            solve_open_preconditions/4, % +Plan0, +DepthBound, -Plan, -Outcome
            solve_open_preconditions/5, % +Plan0, +DepthBound, -Plan, -Outcome, +Options
            unexecuted_action/3,        % +Plan0, -Plan, -Action
            remove_historical_goals/2,  % +Plan0, -Plan
            plan_goals/2,               % +Plan, -Goals
            current_state/1             % -State
          ]).
:- use_module(pop,
              [ pop_search_start/5, pop_search_restart/4, pop_search_resume/4, plan_actions/2,
                initial_plan/2, complete_plan/2
              ]).
:- use_module(library(apply), [maplist/2, maplist/3, exclude/3, partition/4]).
:- use_module(library(lists), [member/2, append/3, select/3]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(debug), [debug/3]).
:- use_module(library(yall), [(>>)/2, (>>)/3]).

/** <module> Continuous partial-order planning: the paper's loop

Russell & Norvig's CONTINUOUS-POP-AGENT as Moya & Vaucheret's framework
has it: the planner never finishes.  Each cycle it takes the newest
perception as the effects of Start (update_effects/1) and repairs its plan
with remove_flaw/4, whose steps are the paper's, each its own predicate,
in this order:

  1. add_new_goals/2: goals given at run time (add_goals/1) and, when the
     plan has no goal left, goals from the goal source;
  2. remove_unsupported_links/2: a link from Start whose fluent no longer
     holds is removed and its condition is open again;
  3. remove_redundant_actions/2: a link whose fluent Start now supplies is
     extended to Start; an action that then supplies nothing is dropped;
     repeated until nothing changes (dropping one action can leave those
     that supplied it with nothing);
  4. solve_open_preconditions/4: pop.pl's search completes the plan
     within the depth bound, or, when that repair does not succeed in
     its share of the cycle's budget, plans the plan's goals afresh with
     the planner's portfolio (the fallback);
  5. unexecuted_action/3: an action whose preconditions all hold in Start
     and that only Start precedes leaves the plan and is the answer; its
     links now start at Start, so if it fails, step 2 notices next cycle;
     otherwise the answer is `noop`;
  6. remove_historical_goals/2: once every goal holds and no action is
     left, the goals are history and are removed, so step 1 fetches new
     ones.

A cycle's search is bounded by the budget of continuouspop_init/2: a
number of plans expanded (max_nodes, what a lockstep caller uses, so
its answers do not depend on the machine) and/or seconds (time_limit).
It is anytime: when step 4 finds no plan in the budget, the answer is
`noop`, the plan returned is the plan it was given (what of the plan
still holds), and the searches are suspended; the next cycle resumes
them where they stopped while the beliefs and that plan are unchanged
(pop_search_resume/4: a search run in pieces expands exactly what it
expands in one), and starts afresh otherwise.  The repair searches
first, for at most half of the budget; the fallback has the rest.  A
plan without steps is one search, of the portfolio.

remove_flaw/4 is pure with respect to the plan term: the plan goes in and
out as an argument, and a test or a top-level query can step it by hand.
What it reads besides the plan is per thread, so several planners run
in one process: the beliefs holds/2 (thread_local, `holds(Fluent, init)`
for each atom of the newest perception), and the *planner setting* that
continuouspop_init/2 records for the calling thread: the domain module,
the goal source, and the search options.  The domain and the goal source
are known to remove_flaw/4 only through that thread-local setting.
*/

:- meta_predicate
    continuouspop_init(+, :).

:- thread_local
    holds/2,
    setting/2,
    pending_goal/1,
    believed/1,                         % Percepts of the newest update_effects/1
    fixed_point/5.                      % Percepts, Context, Plan, Action, Outcome

%   The searches of step 4 that ran out of budget, for the next cycle to
%   resume, are the calling thread's backtrackable global variable
%   `cpop_suspended`: a list of suspended(Role, Key, Kind, Search,
%   Expanded, Live), Role `repair` or `fallback`, Kind `paused` or
%   `no_plan` (exhausted).  b_setval/2 does not copy: a
%   search of thousands of plans is hundreds of thousands of cells, and
%   a copy to a clause and back (assertz/1, retract/1) or to a global
%   variable (nb_setval/2) cost as much as the search piece itself and
%   grew with every cycle (bench/results/agent-2.md).  The loops that
%   call remove_flaw/5 (cli.pl, agent.pl, continuouspop/2) recurse
%   without backtracking over a cycle, so the value lives on; a cycle
%   left by an exception is undone, and its search with it.  A resumed
%   search updates its set of plans seen in place, which no undoing
%   reverts: Live, live(true), is set to live(used) (nb_setarg/3) when
%   the search is taken to be resumed, so a search whose piece was
%   interrupted is never resumed, only started again.

%!  holds(?Fluent, ?Time) is nondet.
%
%   The beliefs of the calling thread's planner: `holds(P, init)` for
%   each atom P of the newest perception (the effects of Start).

%!  continuouspop_init(+Domain, +Options) is det.
%
%   Set the calling thread's planner up: the domain module and
%
%     - goals(+Goals): goals to pursue first (default none);
%     - goal_source(:Closure): call(Closure, Goals) gives new goals when
%       the plan has none left; it may fail (no goals now) or throw (the
%       error is logged and treated as no goals);
%     - max_nodes(+N), time_limit(+Seconds): the search budget of each
%       solve_open_preconditions (default 2000 nodes, no time limit);
%       `inf` for no bound of that kind;
%     - portfolio(+Strategies): the strategies of the fallback search
%       (pop.pl's portfolio/1; default `[[]]`, pop.pl's default);
%     - perceive(:Closure): for continuouspop/2, call(Closure, Percepts)
%       gives the next perception; it fails to end the loop;
%     - execute(:Closure): for continuouspop/2, call(Closure, Action,
%       Plan, Outcome) carries the action out (and may publish the plan;
%       Outcome as remove_flaw/5).
%
%   Beliefs and pending goals are cleared.
%
%   @error existence_error(module, Domain) if Domain is not loaded.

continuouspop_init(Domain, M:Options) :-
    must_be(atom, Domain),
    (   current_module(Domain)
    ->  true
    ;   existence_error(module, Domain)
    ),
    must_be(list, Options),
    retractall(setting(_, _)),
    retractall(holds(_, _)),
    retractall(pending_goal(_)),
    retractall(believed(_)),
    retractall(fixed_point(_, _, _, _, _)),
    assertz(setting(domain, Domain)),
    option(goals(Goals), Options, []),
    must_be(list, Goals),
    add_goals(Goals),
    (   option(goal_source(Source), Options)
    ->  assertz(setting(goal_source, M:Source))
    ;   true
    ),
    forget_searches,
    option(max_nodes(MaxNodes), Options, 2000),
    option(time_limit(TimeLimit), Options, inf),
    option(portfolio(Portfolio), Options, [[]]),
    must_be(list(list), Portfolio),
    assertz(setting(search_options,
                    [max_nodes(MaxNodes), time_limit(TimeLimit), portfolio(Portfolio)])),
    forall(( member(Hook, [perceive, execute]),
             Term =.. [Hook, Closure],
             option(Term, Options)
           ),
           assertz(setting(Hook, M:Closure))).

setting_value(Name, Value) :-
    (   setting(Name, Value0)
    ->  Value = Value0
    ;   existence_error(continuouspop_setting, Name)
    ).

%!  continuouspop(+Plan, +DB) is det.
%
%   The paper's loop: get the perception, update_effects/1, remove_flaw/4,
%   execute the action, again with the repaired plan; until the
%   perceive closure of continuouspop_init/2 fails.

continuouspop(Plan0, DB) :-
    setting_value(perceive, Perceive),
    setting_value(execute, Execute),
    (   call(Perceive, Percepts)
    ->  update_effects(Percepts),
        remove_flaw(Plan0, DB, Plan, Action, Outcome),
        call(Execute, Action, Plan, Outcome),
        continuouspop(Plan, DB)
    ;   true
    ).

%!  empty_plan(-Plan) is det.
%
%   The plan with no step, link or goal.

empty_plan(plan([], [], [], [], [])).

%!  update_effects(+Percepts) is det.
%
%   The beliefs become Percepts: the effects of Start are the perceived
%   state, a list of ground atoms.
%
%   @error type_error(list, Percepts), or type_error(callable, Atom) /
%   instantiation_error for an atom that is not callable and ground.

update_effects(Percepts) :-
    must_be(list, Percepts),
    maplist(must_be_atom, Percepts),
    retractall(holds(_, _)),
    retractall(believed(_)),
    forall(member(P, Percepts), assertz(holds(P, init))),
    assertz(believed(Percepts)).

must_be_atom(P) :-
    must_be(callable, P),
    (   ground(P)
    ->  true
    ;   instantiation_error(P)
    ).

%!  current_state(-State) is det.
%
%   State is the list of atoms believed to hold now.

current_state(State) :-
    findall(P, holds(P, init), State).

%!  add_goals(+Goals) is det.
%
%   Goals join the plan at the next add_new_goals/2.

add_goals(Goals) :-
    must_be(list, Goals),
    forall(member(G, Goals), assertz(pending_goal(G))).

%!  remove_flaw(+Plan0, +DB, -Plan, -Action) is det.
%
%   One cycle of the paper's repair (see the module header).  Action is a
%   step to execute now or `noop`.

remove_flaw(Plan0, DB, Plan, Action) :-
    remove_flaw(Plan0, DB, Plan, Action, _).

%!  remove_flaw(+Plan0, +DB, -Plan, -Action, -Outcome) is det.
%
%   As remove_flaw/4; Outcome is `planned` when the plan was completed,
%   `replan` when no plan was found in the cycle's budget (Plan is then
%   the plan after steps 1-3, and the searches are suspended).

remove_flaw(Plan0, DB, Plan, Action, Outcome) :-
    add_new_goals(Plan0, Plan1),
    remove_unsupported_links(Plan1, Plan2),
    remove_redundant_actions(Plan2, Plan3),
    solve_open_preconditions(Plan3, DB, Plan4, Outcome),
    (   Outcome == planned
    ->  unexecuted_action(Plan4, Plan5, Action),
        remove_historical_goals(Plan5, Plan)
    ;   Action = noop,
        Plan = Plan4,
        debug(cpop(continuous), 'no plan in the budget: ~p', [Plan4])
    ).

%!  continuouspop_cycle(+Percepts, +Context, +Plan0, +DB, -Plan, -Action,
%!                      -Outcome, -How) is det.
%
%   One cycle of the paper's loop on a perception: update_effects/1 with
%   Percepts, then remove_flaw/5, with a short cut at a fixed point.
%   Context is a ground term standing for everything else the cycle
%   reads that the caller sets per perception (say, the goal a goal
%   generator gave, or a waypoint map the domain consults); the caller
%   promises that equal Percepts and Context mean equal such settings.
%
%   remove_flaw/5 is a function of the plan, the beliefs, the pending
%   goals and, when the plan has no goal, the goal source; its search is
%   deterministic when bounded in nodes only.  So when the previous
%   cycle gave back the very plan it was given (Plan == Plan0: say a
%   plan whose next step waits, or goals with no plan within the depth
%   bound) and left no search suspended, and this cycle has the same
%   Percepts, Context and plan, no pending goal, a plan with goals (the
%   source is not consulted) and no time limit, it would compute the
%   same answer again: the previous Plan,
%   Action and Outcome are given at once and How is `fixed_point`.
%   Otherwise the cycle runs in full and How is `repaired`.
%   The beliefs are not asserted again when Percepts equal the previous
%   ones.
%
%   @error as update_effects/1 for Percepts that are not ground atoms.

continuouspop_cycle(Percepts, Context, Plan0, DB, Plan, Action, Outcome, How) :-
    (   believed(Believed),
        Believed == Percepts
    ->  true
    ;   update_effects(Percepts)
    ),
    (   fixed_point(Percepts1, Context1, Plan1, Action0, Outcome0),
        Percepts1 == Percepts,
        Context1 == Context,
        Plan1 == Plan0,
        \+ pending_goal(_)
    ->  Plan = Plan0,
        Action = Action0,
        Outcome = Outcome0,
        How = fixed_point
    ;   retractall(fixed_point(_, _, _, _, _)),
        remove_flaw(Plan0, DB, Plan, Action, Outcome),
        How = repaired,
        (   Plan == Plan0,
            plan_goals(Plan0, [_|_]),
            setting_value(search_options, SearchOptions),
            memberchk(time_limit(inf), SearchOptions),
            \+ searching,
            ground(Context)
        ->  assertz(fixed_point(Percepts, Context, Plan, Action, Outcome))
        ;   true
        )
    ).

%!  plan_goals(+Plan, -Goals) is det.
%
%   Goals are the preconditions of finish: supported or open.

plan_goals(plan(_, _, Ls, Agenda, _), Goals) :-
    findall(G, member(cl(_, G, finish), Ls), Linked),
    findall(G, member(goal(G, finish), Agenda), Open),
    append(Linked, Open, Goals).

%!  add_new_goals(+Plan0, -Plan) is det.
%
%   Plan also pursues the goals given with add_goals/1 and, if Plan0 has
%   no goal at all, those of the goal source.

add_new_goals(Plan0, Plan) :-
    findall(G, retract(pending_goal(G)), Given),
    plan_goals(Plan0, Old),
    (   Old == [],
        Given == []
    ->  source_goals(New)
    ;   New = Given
    ),
    exclude(known_goal(Old), New, Fresh),
    Plan0 = plan(As, Os, Ls, Agenda0, DC),
    maplist([G, goal(G, finish)]>>true, Fresh, Agenda1),
    append(Agenda0, Agenda1, Agenda),
    Plan = plan(As, Os, Ls, Agenda, DC).

known_goal(Old, G) :-
    member(G0, Old),
    G0 == G,
    !.

%   A goal source that fails or throws has no goals now.
source_goals(Goals) :-
    (   setting(goal_source, Source),
        catch(( call(Source, Goals0),
                must_be(list, Goals0)
              ),
              E,
              ( print_message(warning, E),
                fail
              ))
    ->  Goals = Goals0
    ;   Goals = []
    ).

%!  remove_unsupported_links(+Plan0, -Plan) is det.
%
%   A link from Start whose fluent does not hold now is removed and its
%   fluent is an open precondition of its consumer again.

remove_unsupported_links(plan(As, Os, Ls0, Agenda0, DC), plan(As, Os, Ls, Agenda, DC)) :-
    partition(unsupported_link, Ls0, Unsupported, Ls),
    maplist([cl(_, P, B), goal(P, B)]>>true, Unsupported, Reopened),
    append(Reopened, Agenda0, Agenda).

unsupported_link(cl(start, P, _)) :-
    \+ holds(P, init).

%!  remove_redundant_actions(+Plan0, -Plan) is det.
%
%   Extend to Start every link whose fluent Start now supplies (when no
%   step could delete it before its consumer), drop every action that
%   then supplies nothing, and repeat until nothing changes.

remove_redundant_actions(Plan0, Plan) :-
    extend_links(Plan0, Plan1),
    (   drop_useless_action(Plan1, Plan2)
    ->  remove_redundant_actions(Plan2, Plan)
    ;   Plan = Plan1
    ).

extend_links(plan(As, Os, Ls0, Agenda, DC), plan(As, Os, Ls, Agenda, DC)) :-
    maplist(extend_link(As, Os), Ls0, Ls).

extend_link(As, Os, cl(A, P, B), Link) :-
    (   A \== start,
        holds(P, init),
        \+ possible_deleter(As, Os, P, B)
    ->  Link = cl(start, P, B)
    ;   Link = cl(A, P, B)
    ).

%   Some step other than B may come before B and delete P.
possible_deleter(As, Os, P, B) :-
    setting_value(domain, Domain),
    member(act(S, Action), As),
    S \== B,
    \+ ( B \== finish,
         memberchk(B < S, Os)
       ),
    \+ \+ ( Domain:deletes(Action, Q),
            Q = P
          ).

drop_useless_action(plan(As0, Os0, Ls0, Agenda0, DC), plan(As, Os, Ls, Agenda, DC)) :-
    select(act(N, _), As0, As),
    \+ memberchk(cl(N, _, _), Ls0),
    !,
    debug(cpop(continuous), 'redundant action ~p', [N]),
    exclude(link_into(N), Ls0, Ls),
    exclude(goal_of(N), Agenda0, Agenda),
    exclude(ordering_of(N), Os0, Os).

link_into(N, cl(_, _, To)) :-
    To == N.

goal_of(N, goal(_, M)) :-
    M == N.

step_of(N, act(M, _)) :-
    M == N.

ordering_of(N, A < B) :-
    (   A == N
    ->  true
    ;   B == N
    ).

%!  solve_open_preconditions(+Plan0, +DB, -Plan, -Outcome) is det.
%!  solve_open_preconditions(+Plan0, +DB, -Plan, -Outcome, +Options) is det.
%
%   Step 4.  Outcome is `planned` and Plan a complete plan of at most DB
%   steps from the current beliefs: Plan0 completed (the repair) or,
%   failing that, a plan of Plan0's goals made afresh (the fallback,
%   with the portfolio of continuouspop_init/2).  Or Outcome is `replan`
%   and Plan is Plan0: neither found a plan in the budget, and the
%   searches that ran out of it are suspended, to be resumed by the next
%   call on the same beliefs and the same Plan0 (see the module header).
%   The budget is that of continuouspop_init/2 or of Options
%   (max_nodes(N), time_limit(S), portfolio(Strategies)); the repair has
%   at most half of it, first.  The time limit bounds the whole call,
%   setting the searches up included.
%
%   This is det, not a failure for `replan`, because what a call
%   suspends is not copied: failing would undo it.

solve_open_preconditions(Plan0, DB, Plan, Outcome) :-
    setting_value(search_options, Options),
    solve_open_preconditions(Plan0, DB, Plan, Outcome, Options).

solve_open_preconditions(Plan0, DB, Plan, Outcome, Options) :-
    setting_value(domain, Domain),
    Plan0 = plan(As, _, _, _, _),
    length(As, NA),
    (   NA =< DB,
        complete_plan(Domain, Plan0)
    ->  forget_searches,
        Plan = Plan0,
        Outcome = planned
    ;   option(max_nodes(MaxNodes), Options, inf),
        option(time_limit(Seconds), Options, inf),
        option(portfolio(Portfolio), Options, [[]]),
        get_time(T0),
        deadline(T0, Seconds, Deadline),
        current_state(State0),
        msort(State0, State),
        (   As == []
        ->  forget_search(repair),
            search_piece(fallback, Plan0, State, DB, Portfolio, budget(MaxNodes, Deadline),
                         new, Result, _)
        ;   half(MaxNodes, RepairNodes),
            half(Seconds, RepairSeconds),
            deadline(T0, RepairSeconds, RepairDeadline),
            search_piece(repair, Plan0, State, DB, [[]], budget(RepairNodes, RepairDeadline),
                         new, Result0, Repair),
            (   Result0 = plan(_, _)
            ->  forget_search(fallback),
                Result = Result0
            ;   Result0 = no_plan(_, stats(Used, _, _)),
                rest(MaxNodes, Used, FallbackNodes),
                plan_goals(Plan0, Goals),
                initial_plan(Goals, Fresh),
                search_piece(fallback, Fresh, State, DB, Portfolio,
                             budget(FallbackNodes, Deadline), from(Repair), Result, _)
            )
        ),
        debug(cpop(continuous), 'solve_open_preconditions: ~p', [Result]),
        (   Result = plan(Plan, _)
        ->  Outcome = planned
        ;   Plan = Plan0,
            Outcome = replan
        )
    ).

%!  solve_open_preconditions(+Plan0, +DB, -Plan) is semidet.
%
%   As solve_open_preconditions/4 with Outcome `planned`, for a step
%   taken by hand; fails for `replan` (and then nothing stays
%   suspended).

solve_open_preconditions(Plan0, DB, Plan) :-
    solve_open_preconditions(Plan0, DB, Plan, planned).

half(inf, inf) :-
    !.
half(N, Half) :-
    (   integer(N)
    ->  Half is (N + 1) // 2            % one node of one: the repair goes first
    ;   Half is N / 2
    ).

rest(inf, _, inf) :-
    !.
rest(Budget, Used, Rest) :-
    Rest is max(0, Budget - Used).

deadline(_, inf, inf) :-
    !.
deadline(T0, Seconds, Deadline) :-
    Deadline is T0 + Seconds.

%   The seconds from now to Deadline, none if it has passed: a search
%   piece then expands one plan (pop_search_resume/4), so a search
%   always goes on.
seconds_left(inf, inf) :-
    !.
seconds_left(Deadline, Seconds) :-
    get_time(Now),
    Seconds is max(0, Deadline - Now).

%   One piece of the search Role (repair or fallback) for a completion
%   of Plan0, within budget(MaxNodes, Deadline), Deadline a time stamp
%   that bounds setting the search up too: the suspended one resumed if
%   it searches the same, else a new one (`from(Search0)`: sharing the
%   context of Search0, a search from the same state).  Result as
%   pop_search/5, but for the nodes of this piece only: no_plan(Why,
%   stats(Expanded, Generated, Seconds)) when nothing was found, Why
%   `exhausted` (none within the depth bound) or the budget that ran
%   out.  Search is the search after the piece.  A search that found no
%   plan is kept: paused, to go on; exhausted, so that the next cycle on
%   the same key does not search that space again and the fallback has
%   the whole budget.
search_piece(Role, Plan0, State, DB, Portfolio, Budget, From, Result, Search) :-
    Key = key(State, Plan0, DB, Portfolio),
    take_suspended(Role, Key, Taken),
    (   Taken = taken(Kind, Search0, Expanded)
    ->  (   Kind == paused
        ->  resume_piece(Role, Key, Search0, Expanded, Budget, Result, Search)
        ;   suspend(Role, Key, no_plan, Search0, Expanded),
            Result = no_plan(exhausted, stats(0, 0, 0)),
            Search = Search0
        )
    ;   Options = [depth(DB), portfolio(Portfolio)],
        (   From = from(Shared)
        ->  pop_search_restart(Shared, Plan0, Options, Search0)
        ;   setting_value(domain, Domain),
            pop_search_start(Domain, State, Plan0, Options, Search0)
        ),
        resume_piece(Role, Key, Search0, 0, Budget, Result, Search)
    ).

%   Search0, of Before expansions so far, goes on within Budget; unless
%   it found a plan, it is suspended (a search exhausted within the
%   depth bound is kept too, for pop_search_resume/4 would search its
%   last piece again).
resume_piece(Role, Key, Search0, Before, budget(MaxNodes, Deadline), Result, Search) :-
    seconds_left(Deadline, Seconds),
    pop_search_resume(Search0, budget(MaxNodes, Seconds), Result0, Search),
    Result0 =.. [Kind, What, stats(E, G, S)],
    Used is E - Before,
    (   Kind == plan
    ->  Result = plan(What, stats(Used, G, S))
    ;   suspend(Role, Key, Kind, Search, E),
        Result = no_plan(What, stats(Used, G, S))
    ).

suspend(Role, Key, Kind, Search, Expanded) :-
    suspended_searches(Suspended),
    copy_term(Key, Key1),               % the caller's plan may share its variables
    b_setval(cpop_suspended,
             [suspended(Role, Key1, Kind, Search, Expanded, live(true))|Suspended]).

suspended_searches(Suspended) :-
    (   nb_current(cpop_suspended, Suspended0)
    ->  Suspended = Suspended0
    ;   Suspended = []
    ).

%   Taken is taken(Kind, Search, Expanded), the suspended search of
%   Role if it searches Key and is live, marked used, or `none`.  Either
%   way Role's searches leave the suspended ones (one for another key is
%   dropped, so it does not stay on the stacks).  Det: a failure here
%   would undo the dropping.
take_suspended(Role, Key, Taken) :-
    suspended_searches(Suspended0),
    partition(of_role(Role), Suspended0, Mine, Others),
    b_setval(cpop_suspended, Others),
    (   member(suspended(_, Key0, Kind, Search, Expanded, Live), Mine),
        Key0 =@= Key,
        Live = live(true)
    ->  nb_setarg(1, Live, used),
        Taken = taken(Kind, Search, Expanded)
    ;   Taken = none
    ).

forget_searches :-
    b_setval(cpop_suspended, []).

forget_search(Role) :-
    suspended_searches(Suspended0),
    exclude(of_role(Role), Suspended0, Suspended),
    b_setval(cpop_suspended, Suspended).

of_role(Role, suspended(R, _, _, _, _, _)) :-
    R == Role.

%   A search of step 4 is suspended, not at its end.
searching :-
    suspended_searches(Suspended),
    memberchk(suspended(_, _, paused, _, _, _), Suspended).

%!  unexecuted_action(+Plan0, -Plan, -Action) is det.
%
%   Action is the first step, in plan order, that only Start precedes and
%   whose preconditions all hold now (each is linked from Start), taken
%   out of Plan0; the links it supplied now start at Start.  Action is
%   `noop` and Plan = Plan0 when there is none.

unexecuted_action(Plan0, Plan, Action) :-
    Plan0 = plan(As0, Os0, Ls0, Agenda, DC),
    plan_actions(Plan0, Steps),
    (   member(act(N, A), Steps),
        executable(N, Plan0)
    ->  Action = A,
        exclude(step_of(N), As0, As),
        exclude(ordering_of(N), Os0, Os),
        exclude(link_into(N), Ls0, Ls1),
        maplist(resource_link(N), Ls1, Ls),
        Plan = plan(As, Os, Ls, Agenda, DC)
    ;   Action = noop,
        Plan = Plan0
    ).

executable(N, plan(_, Os, Ls, Agenda, _)) :-
    \+ member(_ < N, Os),
    \+ ( member(Goal, Agenda), goal_of(N, Goal) ),
    forall(( member(cl(From, P, To), Ls), To == N ),
           (   From == start,
               holds(P, init)
           )).

resource_link(N, cl(From, P, To), cl(From1, P, To)) :-
    (   From == N
    ->  From1 = start
    ;   From1 = From
    ).

%!  remove_historical_goals(+Plan0, -Plan) is det.
%
%   When Plan0 has no step and no open goal, every goal holds now: they
%   are history and Plan is the empty plan.  Otherwise Plan = Plan0.

remove_historical_goals(Plan0, Plan) :-
    (   Plan0 = plan([], _, Ls, [], _),
        Ls \== [],
        forall(member(cl(From, P, _), Ls),
               (   From == start,
                   holds(P, init)
               ))
    ->  debug(cpop(continuous), 'goals met: ~p', [Ls]),
        empty_plan(Plan)
    ;   Plan = Plan0
    ).
