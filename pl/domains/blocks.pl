:- module(blocks, []).
:- use_module('../pop', [op(_, _, _)]).

/** <module> Blocks world with Russell & Norvig's single move action

`move(Block, From, To)` takes Block off From (a block or `table`) and puts
it on To (a block or `table`).  States are made of `on(Block, Place)` and
`clear(Block)` atoms.  The table is always clear: moving onto it needs no
`clear(table)`, whether or not a state lists one, so preconditions/2 has
one clause for a move to the table and one for a move onto a block.

This is a domain module for pop.pl: it exports nothing; the planner calls
`blocks:preconditions/2`, `blocks:achieves/2` and `blocks:deletes/2`.
*/

preconditions(move(B, From, table), [on(B, From), clear(B), From \= table]).
preconditions(move(B, From, To), [on(B, From), clear(B), clear(To),
                                  To \= table, B \= To, From \= To]).

achieves(move(B, _, To), on(B, To)).
achieves(move(_, From, _), clear(From)).

deletes(move(B, From, _), on(B, From)).
deletes(move(_, _, To), clear(To)).
