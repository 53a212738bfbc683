/*  cpop at the top level: `swipl pl/cpop.pl` loads the framework and the
    example domains, so the README's queries can be typed at the prompt.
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
:- use_module(cpop(domains/blocks), []).
:- use_module(cpop(domains/grid), []).
:- use_module(cpop(team)).                     % the soccer team: team_start/2, add_goal/2, ...

:- initialization(cpop_banner).

cpop_banner :-
    format("cpop loaded: pop, continuouspop, agent, plan_display; domains blocks, grid.~n\c
            Try: ?- plan(blocks, [on(c,a),on(a,table),on(b,table),clear(c),clear(b)],~n\c
            \x20                 [on(a,b),on(b,c)], P), print_plan(P).~n").
