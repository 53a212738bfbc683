/*  Node-rate benchmark: partial plans expanded per CPU second by
    pop:pop_search/5 on gripper 03 and blocks 07 of bench/ipc, with a
    fixed expansion budget, for three versions of pl/pop.pl run one
    after the other in each of three rounds:

      - commit 7476fcf, the baseline issue 14 measured;
      - commit ea5b621, before the node was made cheap;
      - the checkout's.

    Each version is measured in a process of its own (this file run as
    `swipl bench/bench_node_rate.pl --measure POP_FILE`), which loads
    that pop.pl and the checkout's pddl.pl; a commit's pop.pl is read
    with `git show` into a temporary file.  Strategies:

      - issue: the PDDL portfolio of ZLIFO with ADDR taking turns with
        LCFR with h_add, the strategy whose node rate issue 14 measured
        (the same search on every version, so rates compare node for
        node: the expanded counts are printed to show it);
      - pddl_default: pop:pddl_search_options/1, what bin/cpop plan
        runs for PDDL, on the versions that have it.

    CPU time (statistics(cputime)) of the whole pop_search/5 call, its
    context included; the 1-minute load average is printed with each
    round, as a shared machine slows CPU time too (caches), so versions
    are compared within a round: the last column is the rate against
    7476fcf's in the same round.  Inferences per expansion
    (statistics(inferences), the same call) do not depend on the load.
    Run by `make bench` as `swipl -q bench/bench_node_rate.pl`;
    bench/results/ records figures.
*/

:- initialization(main, main).

:- prolog_load_context(directory, Dir),
   atom_concat(Dir, '/..', Top),
   asserta(user:file_search_path(checkout, Top)),
   atom_concat(Dir, '/ipc', IpcDir),
   asserta(user:file_search_path(ipc, IpcDir)).

:- use_module(library(lists), [member/2, append/3]).
:- use_module(library(readutil), [read_line_to_string/2]).
:- use_module(library(process), [process_create/3, process_wait/2]).
:- use_module(library(apply), [maplist/3, foldl/5]).

%   The expansion budget per task: gripper 03 is not solved within it by
%   the issue's portfolio, so the rate is over exactly this many
%   expansions.
budget(20000).

rounds(3).

%   The versions compared, the baseline first.
versions([commit('7476fcf'), commit(ea5b621), checkout]).

tasks([gripper-'03', blocks-'07']).

%   The strategy issue 14 measured 0.5-1.6k expansions/s with.
issue_portfolio([portfolio([[heuristic(addr), flaw_order(zlifo)], []])]).

main :-
    current_prolog_flag(argv, Argv),
    (   Argv = ['--measure', PopFile]
    ->  measure(PopFile)
    ;   compare_versions
    ).

                 /*******************************
                 *      ONE VERSION, MEASURED   *
                 *******************************/

%   Print one row(Task, Strategy, Outcome, Expanded, Cpu, Inferences)
%   term a line for each task and strategy, with the pop.pl of PopFile.
measure(PopFile) :-
    use_module(PopFile, []),
    use_module(checkout(pl/pddl), [pddl_load/5]),
    budget(Budget),
    tasks(Tasks),
    forall(( member(Task, Tasks),
             strategy(Name, Options)
           ),
           measure_task(Task, Name, [depth(200), max_nodes(Budget)|Options])).

strategy(issue, Options) :-
    issue_portfolio(Options).
%   pddl_search_options/1 is called qualified, not imported, so that a
%   pop.pl from before it existed is measured on the issue's strategy
%   only.
strategy(pddl_default, Options) :-
    catch(pop:pddl_search_options(Options), error(existence_error(_, _), _), fail).

measure_task(Dom-Num, Name, Options) :-
    format(atom(DomainRel), '~w/domain.pddl', [Dom]),
    format(atom(ProblemRel), '~w/task~w.pddl', [Dom, Num]),
    absolute_file_name(ipc(DomainRel), DomainFile, [access(read)]),
    absolute_file_name(ipc(ProblemRel), ProblemFile, [access(read)]),
    pddl_load(DomainFile, ProblemFile, Domain, State, Goals),
    pop:initial_plan(Goals, Plan0),
    garbage_collect,
    statistics(inferences, I0),
    statistics(cputime, C0),
    pop:pop_search(Domain, State, Plan0, Result, Options),
    statistics(cputime, C1),
    statistics(inferences, I1),
    Cpu is C1 - C0,
    Inferences is I1 - I0,
    Result =.. [Kind, _, stats(Expanded, _, _)],
    (   Kind == plan
    ->  Outcome = plan
    ;   Result = no_plan(Outcome, _)
    ),
    format("~q.~n", [row(Dom-Num, Name, Outcome, Expanded, Cpu, Inferences)]),
    flush_output.

                 /*******************************
                 *     VERSIONS, SAME ROUND     *
                 *******************************/

compare_versions :-
    budget(Budget),
    rounds(Rounds),
    versions(Versions),
    maplist(version_file, Versions, Files),
    format("node rate: ~d expansions at most, depth 200; ~d rounds, each running ~w~n",
           [Budget, Rounds, Versions]),
    format("~w~t~7|~w~t~19|~w~t~33|~w~t~43|~w~t~55|~w~t~64|~w~t~73|~w~t~82|~w~t~93|~w~n",
           [round, task, strategy, version, result, expanded, 'cpu s', 'nodes/s',
            'inf/node', 'vs 7476fcf']),
    forall(between(1, Rounds, Round),
           round(Round, Versions, Files)),
    forall(member(F-Temp, Files),
           (   Temp == true
           ->  delete_file(F)
           ;   true
           )).

%   File-Temp: the pop.pl of a version, Temp true for a temporary copy
%   of a commit's.
version_file(checkout, File-false) :-
    absolute_file_name(checkout('pl/pop.pl'), File, [access(read)]).
version_file(commit(Commit), File-true) :-
    absolute_file_name(checkout('.'), Top, [file_type(directory)]),
    tmp_file_stream(text, File, Out),
    atom_concat(Commit, ':pl/pop.pl', Spec),
    process_create(path(git), ['-C', Top, show, Spec],
                   [stdout(pipe(Git)), process(Pid)]),
    copy_stream_data(Git, Out),
    close(Git),
    close(Out),
    process_wait(Pid, Status),
    (   Status == exit(0)
    ->  true
    ;   delete_file(File),
        format(user_error, "git show ~w failed: ~w~n", [Spec, Status]),
        halt(1)
    ).

round(Round, Versions, Files) :-
    load_average(Load),
    format("round ~d, load average ~w~n", [Round, Load]),
    foldl(version_rows, Versions, Files, [], Rows),
    tasks(Tasks),
    forall(( member(Task, Tasks),
             member(Strategy, [issue, pddl_default]),
             member(V-Row, Rows),
             Row = row(Task, Strategy, _, _, _, _)
           ),
           print_row(Round, Rows, V, Row)).

version_rows(Version, File-_, Rows0, Rows) :-
    measured_rows(File, Measured),
    findall(Version-Row, member(Row, Measured), New),
    append(Rows0, New, Rows).

measured_rows(PopFile, Rows) :-
    current_prolog_flag(executable, Swipl),
    source_file(main, Script),
    process_create(Swipl, ['-q', Script, '--measure', PopFile],
                   [stdout(pipe(Out)), process(Pid)]),
    read_rows(Out, Rows),
    close(Out),
    process_wait(Pid, _).

read_rows(In, Rows) :-
    read_term(In, T, []),
    (   T == end_of_file
    ->  Rows = []
    ;   Rows = [T|Rows1],
        read_rows(In, Rows1)
    ).

print_row(Round, Rows, Version, row(Dom-Num, Strategy, Outcome, Expanded, Cpu, Inf)) :-
    Rate is Expanded / max(Cpu, 0.001),
    PerNode is Inf / max(Expanded, 1),
    (   versions([Baseline|_]),
        memberchk(Baseline-row(Dom-Num, Strategy, _, BE, BC, _), Rows)
    ->  Ratio is Rate / (BE / max(BC, 0.001)),
        format(atom(Vs), '~2fx', [Ratio])
    ;   Vs = '-'
    ),
    version_name(Version, Name),
    format("~d~t~7|~w ~w~t~19|~w~t~33|~w~t~43|~w~t~55|~d~t~64|~3f~t~73|~0f~t~82|~0f~t~93|~w~n",
           [Round, Dom, Num, Strategy, Name, Outcome, Expanded, Cpu, Rate, PerNode, Vs]).

version_name(commit(C), C).
version_name(checkout, checkout).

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
