:- module(plan_display,
          [ print_plan/1,               % +Plan
            print_plan/2,               % +Stream, +Plan
            plan_dot/2                  % +Plan, -Dot
          ]).
:- use_module(pop, [plan_actions/2]).
:- use_module(library(apply), [maplist/3, exclude/3]).
:- use_module(library(lists), [member/2, append/2]).
:- use_module(library(error), [must_be/2]).

/** <module> Showing a plan: readable text and Graphviz DOT

print_plan/1 lays a plan term of pop.pl out for a person at the top level
or on the command line: the steps in one valid order, then the causal
links, the orderings that links do not already imply, the open
preconditions and the delayed constraints.  plan_dot/2 gives the same
plan as a DOT graph: a box per step (start and finish included), a solid
arrow labelled with the fluent per causal link, a dashed arrow per extra
ordering.  Orderings are shown as their transitive reduction: the plan
keeps the closure, which would bury the picture in implied arrows.
*/

%!  print_plan(+Plan) is det.
%!  print_plan(+Stream, +Plan) is det.
%
%   Write Plan readably to current output or Stream.
%
%   @error type_error(plan, Plan) if Plan is not a plan term.

print_plan(Plan) :-
    current_output(Out),
    print_plan(Out, Plan).

print_plan(Out, Plan) :-
    must_be(plan, Plan),
    Plan = plan(_, _, Ls, Agenda, DC),
    plan_actions(Plan, Steps),
    format(Out, "steps:~n", []),
    (   Steps == []
    ->  format(Out, "  (none)~n", [])
    ;   forall(member(act(N, A), Steps),
               format(Out, "  ~w: ~q~n", [N, A]))
    ),
    format(Out, "causal links:~n", []),
    forall(member(cl(From, P, To), Ls),
           format(Out, "  ~w --~q--> ~w~n", [From, P, To])),
    extra_orderings(Plan, Extra),
    (   Extra == []
    ->  true
    ;   format(Out, "orderings:~n", []),
        forall(member(A < B, Extra), format(Out, "  ~w < ~w~n", [A, B]))
    ),
    (   Agenda == []
    ->  true
    ;   format(Out, "open preconditions:~n", []),
        forall(member(goal(G, N), Agenda), format(Out, "  ~q for ~w~n", [G, N]))
    ),
    (   DC == []
    ->  true
    ;   format(Out, "constraints:~n", []),
        forall(member(C, DC), format(Out, "  ~q~n", [C]))
    ).

%   The orderings of the transitive reduction that no causal link shows.
extra_orderings(plan(_, Os, Ls, _, _), Extra) :-
    exclude(implied(Os), Os, Reduced),
    exclude(linked(Ls), Reduced, Extra).

implied(Os, A < B) :-
    member(A < C, Os),
    memberchk(C < B, Os).

linked(Ls, A < B) :-
    member(cl(From, _, To), Ls),
    From == A,
    To == B,
    !.

%!  plan_dot(+Plan, -Dot) is det.
%
%   Dot is a string holding Plan as a Graphviz digraph.
%
%   @error type_error(plan, Plan) if Plan is not a plan term.

plan_dot(Plan, Dot) :-
    must_be(plan, Plan),
    with_output_to(string(Dot), write_dot(Plan)).

write_dot(Plan) :-
    Plan = plan(_, _, Ls, _, _),
    plan_actions(Plan, Steps),
    format("digraph plan {~n  rankdir=LR;~n  node [shape=box];~n"),
    format("  start [label=\"start\"];~n  finish [label=\"finish\"];~n"),
    forall(member(act(N, A), Steps),
           (   format(string(L0), "~w: ~q", [N, A]),
               dot_escape(L0, L),
               format("  s~w [label=\"~s\"];~n", [N, L])
           )),
    forall(member(cl(From, P, To), Ls),
           (   format(string(L0), "~q", [P]),
               dot_escape(L0, L),
               dot_node(From, F),
               dot_node(To, T),
               format("  ~w -> ~w [label=\"~s\"];~n", [F, T, L])
           )),
    extra_orderings(Plan, Extra),
    forall(member(A < B, Extra),
           (   dot_node(A, F),
               dot_node(B, T),
               format("  ~w -> ~w [style=dashed];~n", [F, T])
           )),
    format("}~n").

dot_node(start, start) :- !.
dot_node(finish, finish) :- !.
dot_node(N, Node) :-
    format(atom(Node), "s~w", [N]).

dot_escape(String, Escaped) :-
    string_codes(String, Codes),
    maplist(escape_code, Codes, Parts),
    append(Parts, Escaped).

escape_code(0'", `\\"`) :- !.
escape_code(0'\\, `\\\\`) :- !.
escape_code(C, [C]).
