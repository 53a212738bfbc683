/*  Planner benchmark: time and plan length of pop:plan/5 on the Sussman
    anomaly, random blocks-world instances of 4 to 10 blocks (fixed
    seeds) and trips on the 28 x 23 navigation grid, and the CPU time of
    the call's context alone (the domain check, the relaxed reachability
    pass of the heuristic: a pop_search/5 with max_nodes(0) stops before
    its first expansion), the mean of five calls after a first one that
    fills the per-thread domain cache.

    Run by `make bench` (scripts/bench.sh) as `swipl -q bench/bench_planner.pl`.
    bench/README.md records the figures.
*/

:- initialization(main, main).

:- prolog_load_context(directory, Dir),
   atom_concat(Dir, '/../pl', PlDir),
   asserta(user:file_search_path(cpop, PlDir)).

:- use_module(cpop(pop), [pop_search/5, initial_plan/2, plan_steps/2]).
:- use_module(cpop(domains/blocks), []).
:- use_module(cpop(domains/grid), []).
:- use_module(library(random), [random_permutation/2, random_between/3]).
:- use_module(library(lists), [nth1/3, last/2, append/3]).
:- use_module(library(apply), [foldl/4, maplist/3]).

%   Blocks-world instances per size and the time-out for each: three
%   seeds for 4 and 5 blocks (all must solve within 1 s), two for 6 to
%   10, so the time-outs keep `make bench` near five minutes.
instances_per_size(N, 3) :-
    N =< 5,
    !.
instances_per_size(_, 2).

timeout_seconds(30).

main :-
    timeout_seconds(Timeout),
    format("~w~t~28|~w~t~42|~w~t~56|~w~t~66|~w~n",
           [instance, seconds, steps, nodes, 'context ms']),
    run(blocks, sussman,
        [on(c, a), on(a, table), on(b, table), clear(c), clear(b)],
        [on(a, b), on(b, c)], [depth(10), time_limit(Timeout)]),
    forall(( between(4, 10, N),
             instances_per_size(N, K),
             between(1, K, Seed)
           ),
           ( blocks_instance(N, Seed, State, Goals),
             format(atom(Name), 'blocks ~d seed ~d', [N, Seed]),
             Depth is 3 * N,
             run(blocks, Name, State, Goals, [depth(Depth), time_limit(Timeout)])
           )),
    forall(member(Trip-To, [2-c(4, 3), 10-c(12, 7), 25-c(27, 20)]),
           ( format(atom(Name), 'grid trip ~d cells', [Trip]),
             Depth is Trip + 5,
             run(grid, Name, [at(c(2, 2))], [at(To)], [depth(Depth), time_limit(Timeout)])
           )).

%   An instance whose open list outgrows the stacks is reported as such
%   (the row says which limit), and the bench goes on with the next.
run(Domain, Name, State, Goals, Options) :-
    initial_plan(Goals, Plan0),
    garbage_collect,
    get_time(T0),
    catch(pop_search(Domain, State, Plan0, Result, Options),
          error(resource_error(Limit), _),
          Result = resource_error(Limit)),
    context_ms(Domain, State, Plan0, Options, Ms),
    (   Result = plan(Plan, stats(Nodes, _, Seconds))
    ->  plan_steps(Plan, Steps),
        length(Steps, Length),
        format("~w~t~28|~3f~t~42|~d~t~56|~d~t~66|~2f~n", [Name, Seconds, Length, Nodes, Ms])
    ;   Result = no_plan(Why, stats(Nodes, _, Seconds))
    ->  format("~w~t~28|~3f~t~42|~w~t~56|~d~t~66|~2f~n", [Name, Seconds, Why, Nodes, Ms])
    ;   Result = resource_error(Limit),
        get_time(T1),
        Seconds is T1 - T0,
        format("~w~t~28|~3f~t~42|~w~t~56|~w~t~66|~2f~n",
               [Name, Seconds, out_of(Limit), '-', Ms])
    ).

%   CPU milliseconds of a planning call's context: the mean of five
%   calls stopped before their first expansion.
context_ms(Domain, State, Plan0, Options, Ms) :-
    Stop = [max_nodes(0)|Options],
    pop_search(Domain, State, Plan0, _, Stop),
    statistics(cputime, C0),
    forall(between(1, 5, _), pop_search(Domain, State, Plan0, _, Stop)),
    statistics(cputime, C1),
    Ms is (C1 - C0)/5*1000.

%!  blocks_instance(+N, +Seed, -State, -Goals) is det.
%
%   A random state and a random goal (both complete towers) of N blocks.
blocks_instance(N, Seed, State, Goals) :-
    set_random(seed(Seed)),
    numlist(1, N, Is),
    maplist([I, B]>>format(atom(B), 'b~d', [I]), Is, Blocks),
    random_towers(Blocks, Towers0),
    towers_atoms(Towers0, State),
    random_towers(Blocks, Towers1),
    towers_atoms(Towers1, GoalAtoms),
    include([A]>>(A = on(_, _)), GoalAtoms, Goals).

random_towers(Blocks, Towers) :-
    random_permutation(Blocks, Perm),
    split_towers(Perm, Towers).

split_towers([], []).
split_towers([B|Bs], [Tower|Towers]) :-
    length([B|Bs], Len),
    random_between(1, Len, Size),
    length(Tower, Size),
    append(Tower, Rest, [B|Bs]),
    split_towers(Rest, Towers).

%   A tower is listed bottom first.
towers_atoms(Towers, Atoms) :-
    foldl(tower_atoms, Towers, [], Atoms).

tower_atoms([Bottom|Above], Atoms0, Atoms) :-
    foldl([B, Below-As0, B-[on(B, Below)|As0]]>>true, Above,
          Bottom-[on(Bottom, table)|Atoms0], Top-Atoms1),
    Atoms = [clear(Top)|Atoms1].
