/*  cpop at the top level: `swipl pl/cpop.pl` loads the planning framework
    (pop, continuouspop, agent, pddl, plan_display) and the example domains,
    so the README's queries can be typed at the prompt.  It needs no
    foreign library: the soccer team, which needs the ZeroMQ binding of
    build/lib, has its own entry file, pl/soccer.pl.
*/

:- prolog_load_context(directory, Dir),
   (   user:file_search_path(cpop, Dir)
   ->  true
   ;   asserta(user:file_search_path(cpop, Dir))
   ).

:- use_module(cpop(pop)).
:- use_module(cpop(continuouspop)).
:- use_module(cpop(agent)).
:- use_module(cpop(plan_display)).
:- use_module(cpop(pddl)).
:- use_module(cpop(domains/blocks), []).
:- use_module(cpop(domains/grid), []).

:- initialization(cpop_banner).

%   The banner is an informational message: shown at an interactive top
%   level, silent under `swipl -q` and in programs that load cpop.
cpop_banner :-
    print_message(informational,
                  format("cpop loaded: pop, continuouspop, agent, pddl, plan_display; \c
                          domains blocks, grid.~n\c
                          Try: ?- plan(blocks, [on(c,a),on(a,table),on(b,table),clear(c),clear(b)],~n\c
                          \x20                 [on(a,b),on(b,c)], P), print_plan(P).", [])).
