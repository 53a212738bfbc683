:- module(grid, [cell/1, grid_size/2]).
:- use_module('../pop', [op(_, _, _)]).

/** <module> Grid navigation: one robot on a 28 x 23 cell field

The navigation domain for the planner's tests and benchmarks, shaped like
the soccer field's grid: cells `c(X, Y)` with 1 =< X =< 28, 1 =< Y =< 23,
one fluent `at(Cell)`, and `move(From, To)` between cells that share a
side or a corner (8 neighbours; 4,850 ground moves).  Which cells are
neighbours is the static relation valid_move/2, so the planner binds a
move's origin from its destination instead of searching for it.
*/

%!  grid_size(-Columns, -Rows) is det.
grid_size(28, 23).

%!  cell(?Cell) is nondet.
%
%   Cell is a cell of the grid.
cell(c(X, Y)) :-
    grid_size(W, H),
    between(1, W, X),
    between(1, H, Y).

preconditions(move(From, To), [at(From), valid_move(From, To)]).

achieves(move(_, To), at(To)).

deletes(move(From, _), at(From)).

valid_move(From, To) << neighbour(From, To).

neighbour(c(X, Y), c(X1, Y1)) :-
    (   ground(c(X, Y))
    ->  step(X, Y, X1, Y1)
    ;   ground(c(X1, Y1))
    ->  step(X1, Y1, X, Y)
    ;   cell(c(X, Y)),
        step(X, Y, X1, Y1)
    ).

step(X, Y, X1, Y1) :-
    grid_size(W, H),
    member(DX-DY, [-1-(-1), -1-0, -1-1, 0-(-1), 0-1, 1-(-1), 1-0, 1-1]),
    X1 is X + DX,
    Y1 is Y + DY,
    between(1, W, X1),
    between(1, H, Y1).
