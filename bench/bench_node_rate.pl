/*  Node-rate benchmark: partial plans expanded per CPU second by
    pop:pop_search/5 on gripper 03 and blocks 07 of bench/ipc, with a
    fixed expansion budget, for two strategies:

      - the PDDL portfolio of ZLIFO with ADDR taking turns with LCFR with
        h_add, the strategy whose node rate issue 14 measured (the same
        search on any version of pop.pl, so rates compare across
        versions node for node);
      - pop:pddl_search_options/1, what bin/cpop plan runs for PDDL.

    CPU time (statistics(cputime)) of the whole pop_search/5 call, its
    context included; the machine's load average is printed with it, as
    a shared machine slows CPU time too (caches).  Inferences per
    expansion (statistics(inferences), the same call) do not depend on
    the load: they compare versions where CPU times on a busy machine
    scatter.  Run by `make bench`
    as `swipl -q bench/bench_node_rate.pl`; bench/results/search.md
    records figures.
*/

:- initialization(main, main).

:- prolog_load_context(directory, Dir),
   atom_concat(Dir, '/../pl', PlDir),
   asserta(user:file_search_path(cpop, PlDir)),
   atom_concat(Dir, '/ipc', IpcDir),
   asserta(user:file_search_path(ipc, IpcDir)).

:- use_module(cpop(pop), [pop_search/5, initial_plan/2]).
:- use_module(cpop(pddl), [pddl_load/5]).
:- use_module(library(lists), [member/2]).
:- use_module(library(readutil), [read_line_to_string/2]).

%   The expansion budget per task: gripper 03 is not solved within it by
%   the issue's portfolio, so the rate is over exactly this many
%   expansions.
budget(20000).

%   The strategy issue 14 measured 0.5-1.6k expansions/s with.
issue_portfolio([portfolio([[heuristic(addr), flaw_order(zlifo)], []])]).

main :-
    budget(Budget),
    load_average(Load),
    format("node rate: ~d expansions at most, depth 200, load average ~w~n",
           [Budget, Load]),
    format("~w~t~14|~w~t~30|~w~t~44|~w~t~56|~w~t~68|~w~t~78|~w~n",
           [task, strategy, result, expanded, 'cpu s', 'nodes/s', 'inferences/node']),
    forall(( member(Task, [gripper-'03', blocks-'07']),
             strategy(Name, Options)
           ),
           rate(Task, Name, [depth(200), max_nodes(Budget)|Options])).

strategy(issue, Options) :-
    issue_portfolio(Options).
%   pddl_search_options/1 is called qualified, not imported, so that this
%   file also measures a pop.pl from before it existed (the issue's
%   strategy only, then).
strategy(pddl_default, Options) :-
    catch(pop:pddl_search_options(Options), error(existence_error(_, _), _), fail).

rate(Dom-Num, Name, Options) :-
    format(atom(DomainRel), '~w/domain.pddl', [Dom]),
    format(atom(ProblemRel), '~w/task~w.pddl', [Dom, Num]),
    absolute_file_name(ipc(DomainRel), DomainFile, [access(read)]),
    absolute_file_name(ipc(ProblemRel), ProblemFile, [access(read)]),
    pddl_load(DomainFile, ProblemFile, Domain, State, Goals),
    initial_plan(Goals, Plan0),
    garbage_collect,
    statistics(inferences, I0),
    statistics(cputime, C0),
    pop_search(Domain, State, Plan0, Result, Options),
    statistics(cputime, C1),
    statistics(inferences, I1),
    Cpu is C1 - C0,
    Result =.. [Kind, _, stats(Expanded, _, _)],
    (   Kind == plan
    ->  Outcome = plan
    ;   Result = no_plan(Outcome, _)
    ),
    Rate is Expanded / max(Cpu, 0.001),
    PerNode is (I1 - I0) / max(Expanded, 1),
    format("~w ~w~t~14|~w~t~30|~w~t~44|~d~t~56|~3f~t~68|~0f~t~78|~0f~n",
           [Dom, Num, Name, Outcome, Expanded, Cpu, Rate, PerNode]).

%   The 1-minute load average, from /proc/loadavg where there is one.
load_average(Load) :-
    (   catch(setup_call_cleanup(open('/proc/loadavg', read, In),
                                 read_line_to_string(In, Line),
                                 close(In)),
              error(_, _), fail),
        split_string(Line, " ", "", [Load|_])
    ->  true
    ;   Load = unknown
    ).
