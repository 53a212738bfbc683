:- module(pddl,
          [ pddl_load/5,              % +DomainFile, +ProblemFile, -Domain, -State, -Goals
            pddl_unload/1,            % +Domain
            pddl_read_domain/2,       % +File, -DomainAst
            pddl_read_problem/2,      % +File, -ProblemAst
            pddl_state/4,             % +Domain, +Text, +Source, -State
            pddl_goals/4,             % +Domain, +Text, +Source, -Goals
            pddl_action_text/3,       % +Domain, +Action, -Text
            pddl_fluent_text/3,       % +Domain, +Fluent, -Text
            pddl_error_message/2      % +Error, -Message
          ]).
:- use_module(library(apply), [maplist/2, maplist/3, maplist/4, foldl/4,
                               exclude/3, partition/4]).
:- use_module(library(lists), [member/2, append/3, append/2, list_to_set/2]).
:- use_module(library(pairs), [pairs_values/2]).
:- use_module(library(assoc), [list_to_assoc/2, get_assoc/3, put_assoc/4,
                               empty_assoc/1, gen_assoc/3, assoc_to_list/2,
                               assoc_to_keys/2]).
:- use_module(library(readutil), [read_file_to_codes/3]).
:- use_module(library(ordsets), [ord_memberchk/2]).
:- use_module(library(error), [must_be/2, existence_error/2]).
:- use_module(library(debug), [debug/3]).

/** <module> PDDL domains and problems as cpop planning domains

This module reads a PDDL domain file and a problem file and compiles them
into a fresh module that answers the same domain interface the Prolog
domains of cpop answer (see pop.pl): preconditions/2, achieves/2,
deletes/2 and static relations `Head << Body`.  It is the paper's future
work (take the STRIPS domains out of Prolog) and lets the planner run on
any STRIPS benchmark and be checked by tools no one here wrote.

The supported subset is `:strips`, `:typing` (type hierarchies, no
`either`), `:negative-preconditions`, `:equality` and domain constants.
Anything else (`:adl`, `:conditional-effects`, `:durative-actions`,
`:fluents`, derived predicates, ...) is rejected up front, naming the
requirement and the file:line:col where it was declared or used.
Features of the subset that a file uses without declaring them (IPC
files often declare `:types` under `:strips` alone) are accepted.

Reading has three layers:

  1. a tokenizer (a DCG over the character codes) that tracks line and
     column, drops `;` comments and folds letter case;
  2. a DCG over the tokens that builds S-expressions, where every list
     ends in an `end(Pos)` item holding the position of its `)`, so an
     "expected ..." error can always name the item found instead;
  3. DCGs over the items of each S-expression for the PDDL grammar.

Compilation:

  - a PDDL name is the Prolog atom of its lower-case spelling
    (`pick-up`, `in-city`);
  - a predicate that no action adds or deletes is static: its `:init`
    facts become `Head << true`; the others are fluents and their
    `:init` facts form the initial state;
  - a type is a unary static relation, `block(a) << true`, holding for
    the objects of the type and of its subtypes; each typed parameter of
    an action becomes such a static precondition;
  - `(= ?x ?y)` in a precondition unifies the two parameters in the
    action schema; `(not (= ?x ?y))` becomes the constraint `X \= Y`;
  - `:negative-preconditions` are compiled away: `(not (p ?x))` becomes
    the complement fluent `'not-p'(X)`, which holds initially for every
    false ground atom of p that such a precondition can need, is
    achieved by the actions that delete p and deleted by those that add
    p.  So the planner stays STRIPS.  (A negated static predicate
    becomes a static complement relation.)

Errors are thrown as error(pddl(Message), pos(File, Line, Col)) and
printed as `File:Line:Col: Message` by pddl_error_message/2 and
print_message/2.
*/

%!  pddl_load(+DomainFile, +ProblemFile, -Domain, -State, -Goals) is det.
%
%   Read and compile a PDDL domain and problem.  Domain is the name of a
%   fresh module answering the cpop domain interface, State the list of
%   fluents that hold initially and Goals the list of goal fluents.
%
%   @error error(pddl(Message), pos(File, Line, Col)) for malformed or
%          unsupported input.
%   @error existence_error(source_sink, File) if a file does not exist.

pddl_load(DomainFile, ProblemFile, Domain, State, Goals) :-
    pddl_read_domain(DomainFile, DomainAst),
    pddl_read_problem(ProblemFile, ProblemAst),
    check_problem(DomainAst, ProblemAst),
    compile_task(DomainAst, ProblemAst, Domain, State, Goals).

%!  pddl_unload(+Domain) is det.
%
%   Remove every clause of a module made by pddl_load/5.

pddl_unload(Domain) :-
    must_be(atom, Domain),
    (   current_module(Domain),
        current_predicate(Domain:pddl_compiled/0)
    ->  forall(( current_predicate(Domain:Name/Arity),
                 functor(Head, Name, Arity),
                 \+ predicate_property(Domain:Head, imported_from(_))
               ),
               abolish(Domain:Name/Arity))
    ;   true
    ).

%!  pddl_read_domain(+File, -Ast) is det.
%
%   Parse a PDDL domain file into its syntax tree:
%   domain(Name, Requirements, Types, Constants, Predicates, Actions),
%   and check it: every type, predicate, constant and variable used is
%   declared, arities match, nothing is declared twice.
%
%   @error error(pddl(Message), pos(File, Line, Col)).

pddl_read_domain(File, Ast) :-
    file_items(File, Item),
    (   Item = l(Items, _),
        Items = [n(define, _)|_]
    ->  once(phrase(domain_def(Ast), Items)),
        check_domain(Ast)
    ;   expected_item('(define (domain NAME) ...)', Item)
    ).

%!  pddl_read_problem(+File, -Ast) is det.
%
%   Parse a PDDL problem file into its syntax tree:
%   problem(Name, DomainName, Objects, Init, Goal).  Only the grammar is
%   checked: the names it uses are checked against a domain by
%   pddl_load/5.
%
%   @error error(pddl(Message), pos(File, Line, Col)).

pddl_read_problem(File, Ast) :-
    file_items(File, Item),
    (   Item = l(Items, _),
        Items = [n(define, _)|_]
    ->  once(phrase(problem_def(Ast), Items))
    ;   expected_item('(define (problem NAME) ...)', Item)
    ).

file_items(File, Item) :-
    must_be(atom, File),
    (   exists_file(File)
    ->  true
    ;   existence_error(source_sink, File)
    ),
    read_file_to_codes(File, Codes, [encoding(utf8)]),
    text_items(Codes, pos(File, 1, 1), Items),
    (   Items = [Item, end(_)]
    ->  true
    ;   Items = [end(P)]
    ->  throw(error(pddl(expected('(define ...)', 'end of file')), P))
    ;   Items = [_, Second|_]
    ->  expected_item('end of file after the definition', Second)
    ).


                 /*******************************
                 *          TOKENIZER           *
                 *******************************/

%   text_items(+Codes, +Pos0, -Items)
%
%   Items are the top-level S-expressions of Codes, followed by
%   end(Pos), Pos the end of the text.

text_items(Codes, Pos0, Items) :-
    phrase(tokens(Pos0, Tokens), Codes),
    sexprs(Tokens, Items).

tokens(P0, Ts) -->
    [C],
    { C == 0'\n },
    !,
    { next_line(P0, P) },
    tokens(P, Ts).
tokens(P0, Ts) -->
    [C],
    { code_type(C, space) },
    !,
    { next_col(P0, 1, P) },
    tokens(P, Ts).
tokens(P0, Ts) -->
    ";",
    !,
    comment_rest,
    tokens(P0, Ts).
tokens(P0, [t(open, P0)|Ts]) -->
    "(",
    !,
    { next_col(P0, 1, P) },
    tokens(P, Ts).
tokens(P0, [t(close, P0)|Ts]) -->
    ")",
    !,
    { next_col(P0, 1, P) },
    tokens(P, Ts).
tokens(P0, [t(word(Word), P0)|Ts]) -->
    word_code(C0),
    !,
    word_codes(Cs, 1, N),
    { atom_codes(Word0, [C0|Cs]),
      downcase_atom(Word0, Word),
      next_col(P0, N, P)
    },
    tokens(P, Ts).
tokens(P, [t(eof, P)]) -->
    [].

% A comment runs to the end of the line; the newline itself is left for
% tokens//2, which counts it.
comment_rest -->
    [C],
    { C \== 0'\n },
    !,
    comment_rest.
comment_rest -->
    [].

word_codes([C|Cs], N0, N) -->
    word_code(C),
    !,
    { N1 is N0 + 1 },
    word_codes(Cs, N1, N).
word_codes([], N, N) -->
    [].

word_code(C) -->
    [C],
    { \+ code_type(C, space),
      C \== 0'(,
      C \== 0'),
      C \== 0';
    }.

next_line(pos(F, L0, _), pos(F, L, 1)) :-
    L is L0 + 1.

next_col(pos(F, L, C0), N, pos(F, L, C)) :-
    C is C0 + N.


                 /*******************************
                 *        S-EXPRESSIONS         *
                 *******************************/

%   sexprs(+Tokens, -Items)
%
%   Items: l(Items, Pos) for a list (its Items end in end(ClosePos)),
%   n(Name, Pos) for a name, v(Name, Pos) for ?Name, k(Name, Pos) for
%   :Name.  The top-level sequence ends in end(EofPos).

sexprs([t(eof, P)], [end(P)]) :-
    !.
sexprs([t(close, P)|_], _) :-
    !,
    throw(error(pddl(unexpected_close), P)).
sexprs(Ts0, [X|Xs]) :-
    sexpr(Ts0, X, Ts1),
    sexprs(Ts1, Xs).

sexpr([t(open, P)|Ts0], l(Items, P), Ts) :-
    list_items(Ts0, P, Items, Ts).
sexpr([t(word(W), P)|Ts], Item, Ts) :-
    word_item(W, P, Item).

list_items([t(close, E)|Ts], _, [end(E)], Ts) :-
    !.
list_items([t(eof, E)|_], Open, _, _) :-
    !,
    throw(error(pddl(unclosed(Open)), E)).
list_items(Ts0, Open, [X|Xs], Ts) :-
    sexpr(Ts0, X, Ts1),
    list_items(Ts1, Open, Xs, Ts).

word_item(W, P, Item) :-
    sub_atom(W, 0, 1, After, First),
    sub_atom(W, 1, After, 0, Rest),
    (   First == '?'
    ->  name_check(Rest, 'a variable name after ?', P),
        Item = v(Rest, P)
    ;   First == ':'
    ->  name_check(Rest, 'a keyword after :', P),
        Item = k(Rest, P)
    ;   Item = n(W, P)
    ).

name_check(Name, What, P) :-
    (   atom_codes(Name, [C|_]),
        code_type(C, alpha)
    ->  true
    ;   throw(error(pddl(expected(What, Name)), P))
    ).


                 /*******************************
                 *        ERROR HELPERS         *
                 *******************************/

expected_item(What, Item) :-
    item_pos(Item, P),
    item_text(Item, Found),
    throw(error(pddl(expected(What, Found)), P)).

item_pos(l(_, P), P).
item_pos(n(_, P), P).
item_pos(v(_, P), P).
item_pos(k(_, P), P).
item_pos(end(P), P).

item_text(l(_, _), '(').
item_text(n(N, _), N).
item_text(v(V, _), T) :-
    atom_concat(?, V, T).
item_text(k(K, _), T) :-
    atom_concat(:, K, T).
item_text(end(pos(_, _, _)), ')').

%   expected(+What)// always throws: the next item is not What.
expected(What) -->
    [Item],
    { expected_item(What, Item) }.

% The last item of the file's top-level sequence is also an end/1: make
% it read "end of file" when the grammar reaches it.
end -->
    end_or(')').

end_or(_) -->
    [end(_)],
    !.
end_or(What) -->
    expected(What).


                 /*******************************
                 *        DOMAIN GRAMMAR        *
                 *******************************/

domain_def(domain(Name, Reqs, Types, Consts, Preds, Actions)) -->
    [n(define, _)],
    sub_list(domain_header(Name), '(domain NAME)'),
    domain_sections(Sections),
    end_or('a domain section (:KEYWORD ...)'),
    { section_values(Sections, requirements, Reqs),
      section_values(Sections, types, Types),
      section_values(Sections, constants, Consts),
      section_values(Sections, predicates, Preds),
      section_values(Sections, action, Actions)
    }.

domain_header(Name) -->
    keyword_name(domain),
    name(Name, _, 'the domain name'),
    end.

section_values(Sections, Kind, Values) :-
    findall(Vs, member(Kind-Vs, Sections), Vss),
    append(Vss, Values).

domain_sections([S|Ss]) -->
    [l([k(Kw, P)|Items], _)],
    !,
    { domain_section(Kw, P, Items, S) },
    domain_sections(Ss).
domain_sections([]) -->
    [].

domain_section(requirements, _, Items, requirements-Reqs) :-
    !,
    phrase(requirements(Reqs), Items).
domain_section(types, _, Items, types-Types) :-
    !,
    phrase(typed_names(name, Types), Items).
domain_section(constants, _, Items, constants-Consts) :-
    !,
    phrase(typed_names(name, Consts), Items).
domain_section(predicates, _, Items, predicates-Preds) :-
    !,
    phrase(predicate_decls(Preds), Items).
domain_section(action, P, Items, action-[Action]) :-
    !,
    phrase(action_def(P, Action), Items).
domain_section(Kw, P, _, _) :-
    unsupported_section(Kw, Req),
    !,
    atom_concat(':', Kw, Section),
    throw(error(pddl(unsupported_requirement(Req, used(Section))), P)).
domain_section(Kw, P, _, _) :-
    atom_concat(':', Kw, Section),
    throw(error(pddl(expected('a domain section (:requirements, :types, :constants, :predicates or :action)',
                              Section)), P)).

unsupported_section(functions, ':numeric-fluents').
unsupported_section('durative-action', ':durative-actions').
unsupported_section(derived, ':derived-predicates').
unsupported_section(constraints, ':constraints').

requirements([req(R, P)|Rs]) -->
    [k(R, P)],
    !,
    { check_requirement(R, P) },
    requirements(Rs).
requirements([]) -->
    [end(_)],
    !.
requirements(_) -->
    expected('a requirement such as :strips').

check_requirement(R, P) :-
    atom_concat(':', R, Req),
    (   supported_requirement(R)
    ->  true
    ;   unsupported_requirement(R)
    ->  throw(error(pddl(unsupported_requirement(Req, declared)), P))
    ;   throw(error(pddl(unknown_requirement(Req)), P))
    ).

supported_requirement(strips).
supported_requirement(typing).
supported_requirement('negative-preconditions').
supported_requirement(equality).

unsupported_requirement(adl).
unsupported_requirement('disjunctive-preconditions').
unsupported_requirement('existential-preconditions').
unsupported_requirement('universal-preconditions').
unsupported_requirement('quantified-preconditions').
unsupported_requirement('conditional-effects').
unsupported_requirement(fluents).
unsupported_requirement('numeric-fluents').
unsupported_requirement('object-fluents').
unsupported_requirement('durative-actions').
unsupported_requirement('duration-inequalities').
unsupported_requirement('continuous-effects').
unsupported_requirement('derived-predicates').
unsupported_requirement('timed-initial-literals').
unsupported_requirement(preferences).
unsupported_requirement(constraints).
unsupported_requirement('action-costs').
unsupported_requirement('domain-axioms').
unsupported_requirement('safety-constraints').
unsupported_requirement('expression-evaluation').
unsupported_requirement('open-world').
unsupported_requirement(ucpop).

%   typed_names(+Kind, -Typed)//
%
%   A PDDL typed list up to the closing parenthesis: `a b - t c`.
%   Kind is name (objects, types) or var (parameters); Typed is a list of
%   typed(Name, Type, Pos), Type `object` where none is given.

typed_names(Kind, Typed) -->
    typed_names(Kind, [], Typed).

typed_names(Kind, Pending, Typed) -->
    typed_item(Kind, Name, P),
    !,
    typed_names(Kind, [Name-P|Pending], Typed).
typed_names(Kind, Pending, Typed) -->
    [n(-, _)],
    !,
    type_name(Type),
    { reverse_typed(Pending, Type, Typed, Rest) },
    typed_names(Kind, [], Rest).
typed_names(_, Pending, Typed) -->
    [end(_)],
    !,
    { reverse_typed(Pending, object, Typed, []) }.
typed_names(name, _, _) -->
    expected('a name, "- TYPE" or '')''').
typed_names(var, _, _) -->
    expected('a variable ?NAME, "- TYPE" or '')''').

typed_item(name, Name, P) -->
    [n(Name, P)],
    { Name \== - }.
typed_item(var, Name, P) -->
    [v(Name, P)].

reverse_typed(Pending, Type, Typed, Tail) :-
    foldl(typed_pending(Type), Pending, Tail, Typed).

typed_pending(Type, Name-P, Typed0, [typed(Name, Type, P)|Typed0]).

type_name(Type) -->
    [n(Type, _)],
    { Type \== - },
    !.
type_name(_) -->
    [l([n(either, P)|_], _)],
    !,
    { throw(error(pddl(unsupported_requirement(':typing', used('(either ...) types'))), P)) }.
type_name(_) -->
    expected('a type name after "-"').

predicate_decls([pred(Name, Args, P)|Ps]) -->
    [l(Items, P)],
    !,
    { phrase(predicate_decl(Name, Args), Items) },
    predicate_decls(Ps).
predicate_decls([]) -->
    [end(_)],
    !.
predicate_decls(_) -->
    expected('a predicate declaration (NAME ?ARG ...)').

predicate_decl(Name, Args) -->
    name(Name, _, 'a predicate name'),
    typed_names(var, Args).

action_def(P, action(Name, Params, Pre, Eff, P)) -->
    name(Name, _, 'the action name'),
    action_parameters(Params),
    action_precondition(Pre),
    action_effect(Eff),
    end.

action_parameters(Params) -->
    [k(parameters, _)],
    !,
    sub_list(typed_names(var, Params), 'a parameter list (?X - TYPE ...)').
action_parameters([]) -->
    [].

action_precondition(Pre) -->
    [k(precondition, _)],
    !,
    goal_description(Pre).
action_precondition([]) -->
    [].

action_effect(Eff) -->
    [k(effect, _)],
    !,
    effect(Eff).
action_effect(_) -->
    [k(K, P)],
    !,
    { atom_concat(':', K, Kw),
      throw(error(pddl(expected(':parameters, :precondition or :effect', Kw)), P))
    }.
action_effect([]) -->
    [].

%   goal_description(-Literals)//
%
%   A precondition or goal: a conjunction of literals, each
%   lit(Sign, Atom) or eq(Sign, Term1, Term2, Pos), Sign + or -.

goal_description(Lits) -->
    formula(gd, Lits).

%   formula(+Kind, -Xs)//
%
%   A parenthesised conjunction of Kind (gd: literals of a goal
%   description, effect: adds and deletes), flattened into the list Xs.

formula(Kind, Xs) -->
    [l(Items, P)],
    !,
    { conjunction(Kind, Items, P, Xs) }.
formula(Kind, _) -->
    { formula_kind(Kind, What, _) },
    expected(What).

formula_kind(gd, 'a precondition or goal (...)', 'a condition (...) or \')\'').
formula_kind(effect, 'an effect (...)', 'an effect (...) or \')\'').

conjunction(_, [end(_)], _, []) :-
    !.
conjunction(Kind, [n(and, _)|Items], _, Xs) :-
    !,
    phrase(conjuncts(Kind, Xss), Items),
    append(Xss, Xs).
conjunction(gd, Items, P, Lits) :-
    gd_list(Items, P, Lits).
conjunction(effect, Items, P, Effs) :-
    effect_list(Items, P, Effs).

conjuncts(Kind, [Xs|Xss]) -->
    [l(Items, P)],
    !,
    { conjunction(Kind, Items, P, Xs) },
    conjuncts(Kind, Xss).
conjuncts(_, []) -->
    [end(_)],
    !.
conjuncts(Kind, _) -->
    { formula_kind(Kind, _, What) },
    expected(What).

gd_list([n(not, _)|Items], P, [Lit]) :-
    !,
    phrase(negated_literal(P, Lit), Items).
gd_list([n(=, _)|Items], P, [eq(+, T1, T2, P)]) :-
    !,
    phrase(equality_terms(T1, T2), Items).
gd_list([n(Op, _)|_], P, _) :-
    gd_connective(Op, Req),
    !,
    format(atom(Construct), '(~w ...)', [Op]),
    throw(error(pddl(unsupported_requirement(Req, used(Construct))), P)).
gd_list(Items, P, [lit(+, Atom)]) :-
    phrase(atom_body(P, Atom), Items).

gd_connective(or, ':disjunctive-preconditions').
gd_connective(imply, ':disjunctive-preconditions').
gd_connective(exists, ':existential-preconditions').
gd_connective(forall, ':universal-preconditions').
gd_connective(preference, ':preferences').
gd_connective(<, ':numeric-fluents').
gd_connective(>, ':numeric-fluents').
gd_connective(<=, ':numeric-fluents').
gd_connective(>=, ':numeric-fluents').

negated_literal(_, Lit) -->
    [l(Items, P)],
    !,
    { negated_item(Items, P, Lit) },
    end.
negated_literal(_, _) -->
    expected('a negated atom (not (PREDICATE ...))').

negated_item([n(=, _)|Items], P, eq(-, T1, T2, P)) :-
    !,
    phrase(equality_terms(T1, T2), Items).
negated_item([n(Op, _)|_], P, _) :-
    (   Op == and
    ;   gd_connective(Op, _)
    ),
    !,
    format(atom(Construct), '(not (~w ...))', [Op]),
    throw(error(pddl(unsupported_requirement(':disjunctive-preconditions', used(Construct))), P)).
negated_item(Items, P, lit(-, Atom)) :-
    phrase(atom_body(P, Atom), Items).

equality_terms(T1, T2) -->
    term(T1, 'a term ?VAR or NAME'),
    term(T2, 'a term ?VAR or NAME'),
    end.

%   atom_body(+Pos, -Atom)// parses `NAME TERM ...` of an atom.
atom_body(P, atom(Name, Terms, P)) -->
    name(Name, _, 'a predicate name'),
    terms(Terms).

terms([T|Ts]) -->
    term(T, _),
    !,
    terms(Ts).
terms([]) -->
    [end(_)],
    !.
terms(_) -->
    expected('a term ?VAR or NAME, or '')''').

term(var(V, P), _) -->
    [v(V, P)],
    !.
term(obj(N, P), _) -->
    [n(N, P)],
    !.
term(_, What) -->
    { nonvar(What) },
    expected(What).

%   effect(-Effects)// : a conjunction of add(Atom) and del(Atom).
effect(Effs) -->
    formula(effect, Effs).

effect_list([n(not, _)|Items], _, [del(Atom)]) :-
    !,
    phrase(negated_effect(Atom), Items).
effect_list([n(Op, _)|_], P, _) :-
    effect_connective(Op, Req),
    !,
    format(atom(Construct), '(~w ...)', [Op]),
    throw(error(pddl(unsupported_requirement(Req, used(Construct))), P)).
effect_list(Items, P, [add(Atom)]) :-
    phrase(atom_body(P, Atom), Items).

effect_connective(when, ':conditional-effects').
effect_connective(forall, ':conditional-effects').
effect_connective(increase, ':numeric-fluents').
effect_connective(decrease, ':numeric-fluents').
effect_connective(assign, ':numeric-fluents').
effect_connective('scale-up', ':numeric-fluents').
effect_connective('scale-down', ':numeric-fluents').
effect_connective(or, ':adl').
effect_connective(=, ':equality').

negated_effect(Atom) -->
    [l(Items, P)],
    !,
    { (   Items = [n(Op, _)|_],
          effect_connective(Op, Req)
      ->  format(atom(Construct), '(not (~w ...))', [Op]),
          throw(error(pddl(unsupported_requirement(Req, used(Construct))), P))
      ;   phrase(atom_body(P, Atom), Items)
      )
    },
    end.
negated_effect(_) -->
    expected('an atom to delete (not (PREDICATE ...))').


                 /*******************************
                 *        PROBLEM GRAMMAR       *
                 *******************************/

problem_def(problem(Name, DomainName, Objects, Init, Goal)) -->
    [n(define, _)],
    sub_list(problem_header(Name), '(problem NAME)'),
    problem_sections(Sections),
    [end(EndPos)],
    !,
    { (   memberchk(domain-DomainName, Sections)
      ->  true
      ;   throw(error(pddl(expected('a (:domain NAME) section', ')')), EndPos))
      ),
      section_values(Sections, objects, Objects),
      section_values(Sections, init, Init),
      (   memberchk(goal-Goal, Sections)
      ->  true
      ;   throw(error(pddl(expected('a (:goal ...) section', ')')), EndPos))
      )
    }.
problem_def(_) -->
    [n(define, _)],
    sub_list(problem_header(_), '(problem NAME)'),
    problem_sections(_),
    expected('a problem section (:KEYWORD ...) or '')''').

problem_header(Name) -->
    keyword_name(problem),
    name(Name, _, 'the problem name'),
    end.

problem_sections([S|Ss]) -->
    [l([k(Kw, P)|Items], LP)],
    !,
    { problem_section(Kw, P, LP, Items, S) },
    problem_sections(Ss).
problem_sections([]) -->
    [].

problem_section(domain, _, _, Items, domain-name(Name, P)) :-
    !,
    phrase(( name(Name, P, 'the domain name'), end ), Items).
problem_section(requirements, _, _, Items, requirements-Reqs) :-
    !,
    phrase(requirements(Reqs), Items).
problem_section(objects, _, _, Items, objects-Objects) :-
    !,
    phrase(typed_names(name, Objects), Items).
problem_section(init, _, _, Items, init-Init) :-
    !,
    phrase(init_atoms(Init), Items).
problem_section(goal, _, LP, Items, goal-goal(Lits, LP)) :-
    !,
    phrase(( goal_description(Lits), end ), Items).
problem_section(metric, _, _, _, metric-[]) :-
    !.
problem_section(Kw, P, _, _, _) :-
    unsupported_section(Kw, Req),
    !,
    atom_concat(':', Kw, Section),
    throw(error(pddl(unsupported_requirement(Req, used(Section))), P)).
problem_section(Kw, P, _, _, _) :-
    atom_concat(':', Kw, Section),
    throw(error(pddl(expected('a problem section (:domain, :requirements, :objects, :init or :goal)',
                              Section)), P)).

init_atoms([Atom|Atoms]) -->
    [l(Items, P)],
    !,
    { init_atom(Items, P, Atom) },
    init_atoms(Atoms).
init_atoms([]) -->
    [end(_)],
    !.
init_atoms(_) -->
    expected('a ground atom (PREDICATE NAME ...) or '')''').

init_atom([n(=, _)|_], P, _) :-
    !,
    throw(error(pddl(unsupported_requirement(':numeric-fluents', used('(= ...) in :init'))), P)).
init_atom([n(not, _)|_], P, _) :-
    !,
    throw(error(pddl(expected('a ground atom (the initial state lists true atoms only)', not)), P)).
init_atom(Items, P, Atom) :-
    phrase(atom_body(P, Atom), Items).


                 /*******************************
                 *        SHARED GRAMMAR        *
                 *******************************/

sub_list(NT, _) -->
    [l(Items, _)],
    !,
    { phrase(NT, Items) }.
sub_list(_, What) -->
    expected(What).

keyword_name(Name) -->
    [n(Name, _)],
    !.
keyword_name(Name) -->
    expected(Name).

name(Name, P, _) -->
    [n(Name, P)],
    { Name \== - },
    !.
name(_, _, What) -->
    expected(What).


                 /*******************************
                 *        SEMANTIC CHECKS       *
                 *******************************/

%   The checks walk the syntax trees with a table of what is declared:
%   decls(Types, Preds, Objects), assocs from
%     type name      -> type(Parent, Pos)
%     predicate name -> pred(ArgTypes, Pos)
%     object name    -> obj(Type, Pos)

domain_decls(domain(_, _, Types, Consts, Preds, _), decls(TypeA, PredA, ObjA)) :-
    empty_assoc(T0),
    put_assoc(object, T0, type(none, builtin), T1),
    foldl(declare_type, Types, T1, T2),
    foldl(declare_parent_type, Types, T2, TypeA),
    maplist(check_type_acyclic(TypeA), Types),
    empty_assoc(P0),
    foldl(declare_predicate(TypeA), Preds, P0, PredA),
    empty_assoc(O0),
    foldl(declare_object(TypeA), Consts, O0, ObjA).

declare_type(typed(T, Parent, P), A0, A) :-
    (   get_assoc(T, A0, type(Parent0, P0))
    ->  (   P0 == implicit
        ->  put_assoc(T, A0, type(Parent, P), A)
        ;   Parent0 == Parent
        ->  A = A0
        ;   T == object
        ->  throw(error(pddl(builtin_type(object)), P))
        ;   throw(error(pddl(duplicate(type, T, P0)), P))
        )
    ;   put_assoc(T, A0, type(Parent, P), A)
    ).

% A type used only as a parent (`truck - vehicle` with no `vehicle - X`)
% is a subtype of object, as PDDL has it.
declare_parent_type(typed(_, Parent, _), A0, A) :-
    (   get_assoc(Parent, A0, _)
    ->  A = A0
    ;   put_assoc(Parent, A0, type(object, implicit), A)
    ).

check_type_acyclic(TypeA, typed(T, _, P)) :-
    type_ancestors(TypeA, T, [T], P, _).

type_ancestors(TypeA, T, Seen, P, [T|Ts]) :-
    get_assoc(T, TypeA, type(Parent, _)),
    (   Parent == none
    ->  Ts = []
    ;   memberchk(Parent, Seen)
    ->  throw(error(pddl(type_cycle(Parent)), P))
    ;   type_ancestors(TypeA, Parent, [Parent|Seen], P, Ts)
    ).

declare_predicate(TypeA, pred(Name, Args, P), A0, A) :-
    (   get_assoc(Name, A0, pred(_, P0))
    ->  throw(error(pddl(duplicate(predicate, Name, P0)), P))
    ;   true
    ),
    maplist(declared_arg_type(TypeA), Args, ArgTypes),
    put_assoc(Name, A0, pred(ArgTypes, P), A).

declared_arg_type(TypeA, typed(_, Type, P), Type) :-
    check_type_declared(TypeA, Type, P).

check_type_declared(TypeA, Type, P) :-
    (   get_assoc(Type, TypeA, _)
    ->  true
    ;   throw(error(pddl(undeclared(type, Type)), P))
    ).

declare_object(TypeA, typed(Name, Type, P), A0, A) :-
    check_type_declared(TypeA, Type, P),
    (   get_assoc(Name, A0, obj(Type0, P0))
    ->  (   Type0 == Type
        ->  A = A0
        ;   throw(error(pddl(duplicate(object, Name, P0)), P))
        )
    ;   put_assoc(Name, A0, obj(Type, P), A)
    ).

check_domain(Domain) :-
    domain_decls(Domain, Decls),
    Domain = domain(_, _, _, _, _, Actions),
    foldl(check_action(Decls), Actions, [], _).

check_action(Decls, action(Name, Params, Pre, Eff, P), Seen, [Name-P|Seen]) :-
    (   memberchk(Name-P0, Seen)
    ->  throw(error(pddl(duplicate(action, Name, P0)), P))
    ;   true
    ),
    Decls = decls(TypeA, _, _),
    foldl(check_parameter(TypeA), Params, [], _),
    pairs_of_params(Params, Vars),
    maplist(check_literal(Decls, Vars, in(Name, precondition)), Pre),
    maplist(check_effect(Decls, Vars, Name), Eff).

check_parameter(TypeA, typed(V, Type, P), Seen, [V-P|Seen]) :-
    (   memberchk(V-P0, Seen)
    ->  throw(error(pddl(duplicate(parameter, V, P0)), P))
    ;   true
    ),
    check_type_declared(TypeA, Type, P).

pairs_of_params(Params, Vars) :-
    findall(V-Type, member(typed(V, Type, _), Params), Vars).

check_literal(Decls, Vars, Where, Lit) :-
    literal_check(Lit, Decls, Vars, Where).

literal_check(lit(_, Atom), Decls, Vars, Where) :-
    check_atom(Decls, Vars, Where, Atom).
literal_check(eq(_, T1, T2, _), Decls, Vars, Where) :-
    term_check(T1, Decls, Vars, Where, _),
    term_check(T2, Decls, Vars, Where, _).

check_effect(Decls, Vars, Name, Eff) :-
    arg(1, Eff, Atom),
    check_atom(Decls, Vars, in(Name, effect), Atom).

%   check_atom(+Decls, +Vars, +Where, +Atom)
%
%   Atom names a declared predicate with the right number of arguments,
%   each a declared object or, in an action, one of its parameters.  In
%   the problem (Vars = ground) the objects must also be of the types
%   the predicate declares.

check_atom(Decls, Vars, Where, atom(Pred, Terms, P)) :-
    Decls = decls(TypeA, PredA, _),
    (   get_assoc(Pred, PredA, pred(ArgTypes, DeclPos))
    ->  true
    ;   throw(error(pddl(undeclared(predicate, Pred)), P))
    ),
    length(ArgTypes, Arity),
    length(Terms, N),
    (   N == Arity
    ->  true
    ;   throw(error(pddl(arity(Pred, Arity, N, DeclPos)), P))
    ),
    maplist(check_term(Decls, Vars, Where), Terms, TermTypes),
    (   Vars == ground
    ->  check_arg_types(Terms, TermTypes, ArgTypes, TypeA, Pred, 1)
    ;   true
    ).

check_term(Decls, Vars, Where, Term, Type) :-
    term_check(Term, Decls, Vars, Where, Type).

term_check(var(V, P), _, Vars, Where, Type) :-
    (   Vars == ground
    ->  atom_concat(?, V, Text),
        throw(error(pddl(expected('a ground atom (objects only)', Text)), P))
    ;   memberchk(V-Type, Vars)
    ->  true
    ;   throw(error(pddl(unbound_variable(V, Where)), P))
    ).
term_check(obj(Name, P), decls(_, _, ObjA), _, _, Type) :-
    (   get_assoc(Name, ObjA, obj(Type, _))
    ->  true
    ;   throw(error(pddl(undeclared(object, Name)), P))
    ).

check_arg_types([], [], [], _, _, _).
check_arg_types([obj(Name, P)|Terms], [Type|Types], [ArgType|ArgTypes],
                TypeA, Pred, I) :-
    (   subtype(TypeA, Type, ArgType)
    ->  true
    ;   throw(error(pddl(type_mismatch(Name, Type, Pred, I, ArgType)), P))
    ),
    I1 is I + 1,
    check_arg_types(Terms, Types, ArgTypes, TypeA, Pred, I1).

subtype(_, T, T) :-
    !.
subtype(_, _, object) :-
    !.
subtype(TypeA, T, Super) :-
    get_assoc(T, TypeA, type(Parent, _)),
    Parent \== none,
    subtype(TypeA, Parent, Super).

check_problem(Domain, problem(_, name(DomainName, DP), Objects, Init, goal(Goal, _))) :-
    Domain = domain(Name, _, _, _, _, _),
    (   DomainName == Name
    ->  true
    ;   throw(error(pddl(domain_mismatch(DomainName, Name)), DP))
    ),
    problem_decls(Domain, Objects, Decls),
    maplist(check_atom(Decls, ground, init), Init),
    maplist(check_literal(Decls, ground, goal), Goal).

problem_decls(Domain, Objects, decls(TypeA, PredA, ObjA)) :-
    domain_decls(Domain, decls(TypeA, PredA, ObjA0)),
    foldl(declare_object(TypeA), Objects, ObjA0, ObjA).


                 /*******************************
                 *          COMPILATION         *
                 *******************************/

%   compile_task(+DomainAst, +ProblemAst, -Module, -State, -Goals)
%
%   The module holds, besides the domain interface, what the text
%   interface needs to map PDDL atoms in and out:
%     pddl_predicate(Name, Arity, Functor, Kind)   Kind fluent or static
%     pddl_complement(Fluent, Complement)          ground, negated fluents
%     pddl_action_name(Functor, Arity, Name)
%     pddl_decls(Decls)                            the declarations, to check text

compile_task(DomainAst, ProblemAst, M, State, Goals) :-
    DomainAst = domain(DomainName, _, _, _, Preds, Actions0),
    ProblemAst = problem(_, _, Objects, Init, goal(Goal, _)),
    problem_decls(DomainAst, Objects, Decls),
    Decls = decls(TypeA, _, ObjA),
    new_module(DomainName, M),
    changed_predicates(Actions0, Changed),
    negated_predicates(Actions0, Goal, Negated),
    predicate_functors(Preds, Changed, Negated, TypeA, Names),
    maplist(compile_action(Names), Actions0, Actions1),
    exclude(==(impossible), Actions1, Actions),
    assoc_to_objects(ObjA, ObjectTypes),
    complement_universe(Actions0, Goal, Negated, ObjectTypes, TypeA, Universe),
    maplist(ground_atom(Names), Init, InitAtoms),
    partition(is_static_atom(Names), InitAtoms, StaticAtoms, State0),
    complement_atoms(Universe, Names, InitAtoms, Complements),
    partition(static_complement(Names), Complements, StaticComplements,
              FluentComplements),
    pairs_values(FluentComplements, FluentNegs),
    pairs_values(StaticComplements, StaticNegs),
    append(State0, FluentNegs, State1),
    list_to_set(State1, State),
    type_facts(ObjectTypes, TypeA, Names, TypeFacts),
    append([StaticAtoms, StaticNegs, TypeFacts], Statics),
    maplist(goal_atom(Names), Goal, GoalAtoms0),
    exclude(static_goal_holds(Names, Statics), GoalAtoms0, GoalAtoms1),
    list_to_set(GoalAtoms1, Goals),
    assert_module(M, Decls, Names, Actions, Statics, Universe),
    debug(cpop(pddl), 'compiled ~w: ~D actions, ~D static facts, ~D fluents in init',
          [M, Actions, Statics, State]).

% flag/3 is atomic: threads may load tasks at the same time.
new_module(DomainName, M) :-
    flag(pddl_domains, N0, N0 + 1),
    N is N0 + 1,
    format(atom(M), 'pddl_~w_~d', [DomainName, N]).

% The predicates some action adds or deletes: the fluents.
changed_predicates(Actions, Changed) :-
    findall(P, ( member(action(_, _, _, Eff, _), Actions),
                 member(E, Eff),
                 arg(1, E, atom(P, _, _))
               ), Ps),
    list_to_set(Ps, Changed).

% The predicates that occur negated in a precondition or in the goal.
negated_predicates(Actions, Goal, Negated) :-
    findall(P, ( (   member(action(_, _, Pre, _, _), Actions),
                     member(lit(-, atom(P, _, _)), Pre)
                 ;   member(lit(-, atom(P, _, _)), Goal)
                 )
               ), Ps),
    list_to_set(Ps, Negated).

%   predicate_functors(+Preds, +Changed, +Negated, +TypeA, -Names)
%
%   Names is names(PredA, NegA, TypeA2): for each predicate its
%   pred(Functor, Kind), for each negated predicate the functor of its
%   complement, for each type the functor of its unary relation.  A
%   PDDL name keeps its spelling unless that would clash with another
%   relation of the same arity.

predicate_functors(Preds, Changed, Negated, TypeA, names(PredA, NegA, TypeFA)) :-
    findall(Name/Arity, ( member(pred(Name, Args, _), Preds),
                          length(Args, Arity)
                        ), Taken0),
    foldl(predicate_functor(Changed), Preds, t(Taken0, []), t(Taken1, PredPairs)),
    list_to_assoc(PredPairs, PredA),
    foldl(complement_functor(Preds), Negated, t(Taken1, []), t(Taken2, NegPairs)),
    list_to_assoc(NegPairs, NegA),
    assoc_to_keys(TypeA, Types),
    foldl(type_functor, Types, t(Taken2, []), t(_, TypePairs)),
    list_to_assoc(TypePairs, TypeFA).

predicate_functor(Changed, pred(Name, Args, _), t(Taken, Pairs),
                  t(Taken, [Name-pred(F, Kind, Arity)|Pairs])) :-
    length(Args, Arity),
    fresh_functor(Name, Arity, [], F),
    (   memberchk(Name, Changed)
    ->  Kind = fluent
    ;   Kind = static
    ).

complement_functor(Preds, Name, t(Taken0, Pairs), t(Taken, [Name-F|Pairs])) :-
    memberchk(pred(Name, Args, _), Preds),
    length(Args, Arity),
    atom_concat('not-', Name, F0),
    fresh_functor(F0, Arity, Taken0, F),
    Taken = [F/Arity|Taken0].

type_functor(Type, t(Taken0, Pairs), t(Taken, [Type-F|Pairs])) :-
    fresh_functor(Type, 1, Taken0, F),
    Taken = [F/1|Taken0].

% A relation may not take the name of a Prolog built-in either: the
% planner calls static relations and tests in the domain module.
fresh_functor(F0, Arity, Taken, F) :-
    (   (   memberchk(F0/Arity, Taken)
        ;   functor(Head, F0, Arity),
            predicate_property(system:Head, defined)
        ;   memberchk(F0/Arity, [preconditions/2, achieves/2, deletes/2,
                                 static/1, (<<)/2, (<-)/2])
        )
    ->  atom_concat(F0, '_', F1),
        fresh_functor(F1, Arity, Taken, F)
    ;   F = F0
    ).

%   compile_action(+Names, +ActionAst, -Compiled)
%
%   Compiled is action(Name, Term, Preconditions, Adds, Deletes), or
%   impossible when its equality preconditions can never hold.

compile_action(Names, action(Name, Params, Pre, Eff, _), Compiled) :-
    length(Params, Arity),
    length(Vars, Arity),
    maplist(param_binding, Params, Vars, Bindings),
    list_to_assoc(Bindings, VarA),
    action_functor(Name, Arity, Functor),
    Action =.. [Functor|Vars],
    (   equalities_hold(Pre, VarA)
    ->  partition_preconditions(Pre, Names, VarA, Fluents, Statics, Inequalities0),
        (   inequalities(Inequalities0, Inequalities)
        ->  param_type_tests(Params, Vars, [Fluents, Statics], Names, TypeTests),
            effects(Eff, Names, VarA, Adds, Deletes),
            append([Fluents, Statics, TypeTests, Inequalities], Preconds),
            Compiled = action(Name, Action, Preconds, Adds, Deletes)
        ;   Compiled = impossible
        )
    ;   Compiled = impossible
    ),
    (   Compiled == impossible
    ->  debug(cpop(pddl), 'action ~w can never apply (equality)', [Name])
    ;   true
    ).

param_binding(typed(V, _, _), Var, V-Var).

% `start` and `finish` name the planner's own steps.
action_functor(Name, Arity, Functor) :-
    (   memberchk(Name/Arity, [start/0, finish/0])
    ->  atom_concat(Name, '_', Functor)
    ;   Functor = Name
    ).

equalities_hold(Pre, VarA) :-
    foldl(bind_equality(VarA), Pre, _, _).

bind_equality(VarA, eq(+, T1, T2, _), _, _) :-
    !,
    term_value(T1, VarA, X),
    term_value(T2, VarA, Y),
    X = Y.
bind_equality(_, _, _, _).

term_value_in(VarA, T, X) :-
    term_value(T, VarA, X).

term_value(var(V, _), VarA, X) :-
    get_assoc(V, VarA, X).
term_value(obj(O, _), _, O).

partition_preconditions([], _, _, [], [], []).
partition_preconditions([L|Ls], Names, VarA, Fs, Ss, Is) :-
    (   L = eq(+, _, _, _)
    ->  partition_preconditions(Ls, Names, VarA, Fs, Ss, Is)
    ;   L = eq(-, T1, T2, _)
    ->  term_value(T1, VarA, X),
        term_value(T2, VarA, Y),
        Is = [X \= Y|Is1],
        partition_preconditions(Ls, Names, VarA, Fs, Ss, Is1)
    ;   literal_term(L, Names, VarA, Term, Kind),
        (   Kind == fluent
        ->  Fs = [Term|Fs1],
            partition_preconditions(Ls, Names, VarA, Fs1, Ss, Is)
        ;   Ss = [Term|Ss1],
            partition_preconditions(Ls, Names, VarA, Fs, Ss1, Is)
        )
    ).

%   literal_term(+Literal, +Names, +VarA, -Term, -Kind)
%
%   The relation a literal stands for: the atom, or the complement of a
%   negated one; Kind is the kind of its predicate.
literal_term(lit(Sign, atom(Pred, Terms, _)), names(PredA, NegA, _), VarA, Term, Kind) :-
    get_assoc(Pred, PredA, pred(F0, Kind, _)),
    (   Sign == (+)
    ->  F = F0
    ;   get_assoc(Pred, NegA, F)
    ),
    maplist(term_value_in(VarA), Terms, Args),
    Term =.. [F|Args].

% Drop inequalities already true; fail if one can never hold.
inequalities([], []).
inequalities([X \= Y|Is0], Is) :-
    (   X == Y
    ->  fail
    ;   ?=(X, Y)
    ->  inequalities(Is0, Is)
    ;   Is = [X \= Y|Is1],
        inequalities(Is0, Is1)
    ).

%   param_type_tests(+Params, +Vars, +Bound, +Names, -Tests)
%
%   A type relation for each typed parameter.  A parameter of type
%   object gets one only when no precondition would bind it (its
%   variable occurs in no fluent or static precondition of Bound, only
%   in effects or nowhere), so that every step of a plan is ground.
param_type_tests([], [], _, _, []).
param_type_tests([typed(_, Type, _)|Ps], [Var|Vars], Bound, Names, Tests) :-
    Names = names(_, _, TypeFA),
    (   (   Type \== object
        ;   var(Var),
            term_variables(Bound, BoundVars),
            \+ ( member(B, BoundVars),
                  B == Var
                )
        )
    ->  get_assoc(Type, TypeFA, F),
        Test =.. [F, Var],
        Tests = [Test|Tests1]
    ;   Tests = Tests1
    ),
    param_type_tests(Ps, Vars, Bound, Names, Tests1).

% An add of a negated p deletes not-p, a delete of p adds not-p; those
% come after the action's own effects.
effects(Eff, Names, VarA, Adds, Deletes) :-
    effect_terms(Eff, add, Names, VarA, Adds0, NegDels),
    effect_terms(Eff, del, Names, VarA, Dels0, NegAdds),
    append(Adds0, NegAdds, Adds1),
    append(Dels0, NegDels, Dels1),
    list_to_set(Adds1, Adds),
    list_to_set(Dels1, Deletes).

effect_terms([], _, _, _, [], []).
effect_terms([E|Es], Kind, Names, VarA, Terms, Negs) :-
    (   E =.. [Kind, Atom]
    ->  literal_term(lit(+, Atom), Names, VarA, Term, _),
        Terms = [Term|Terms1],
        Atom = atom(Pred, _, _),
        Names = names(_, NegA, _),
        (   get_assoc(Pred, NegA, _)
        ->  literal_term(lit(-, Atom), Names, VarA, Neg, _),
            Negs = [Neg|Negs1]
        ;   Negs = Negs1
        )
    ;   Terms = Terms1,
        Negs = Negs1
    ),
    effect_terms(Es, Kind, Names, VarA, Terms1, Negs1).

assoc_to_objects(ObjA, ObjectTypes) :-
    assoc_to_list(ObjA, Pairs),
    findall(O-T, member(O-obj(T, _), Pairs), ObjectTypes).

%   complement_universe(+Actions, +Goal, +Negated, +ObjectTypes, +TypeA, -Universe)
%
%   The ground atoms of the negated predicates whose complement some
%   precondition or goal can ask for: the products of the objects that
%   fit the parameter types (and the predicate's argument types).

complement_universe(Actions, Goal, Negated, ObjectTypes, TypeA, Universe) :-
    findall(atom(P, Objs),
            negated_instance(Actions, Goal, Negated, ObjectTypes, TypeA, P, Objs),
            Atoms),
    sort(Atoms, Universe).

negated_instance(Actions, _, _, ObjectTypes, TypeA, P, Objs) :-
    member(action(_, Params, Pre, _, _), Actions),
    member(lit(-, atom(P, Terms, _)), Pre),
    maplist(term_object(Params, ObjectTypes, TypeA), Terms, Objs).
negated_instance(_, Goal, _, _, _, P, Objs) :-
    member(lit(-, atom(P, Terms, _)), Goal),
    maplist(term_value_in(t), Terms, Objs).

term_object(_, _, _, obj(O, _), O).
term_object(Params, ObjectTypes, TypeA, var(V, _), O) :-
    memberchk(typed(V, Type, _), Params),
    member(O-OType, ObjectTypes),
    subtype(TypeA, OType, Type).

ground_atom(Names, atom(Pred, Terms, _), Term) :-
    empty_assoc(VarA),
    literal_term(lit(+, atom(Pred, Terms, _)), Names, VarA, Term, _).

is_static_atom(names(PredA, _, _), Term) :-
    functor(Term, F, N),
    gen_assoc(_, PredA, pred(F, static, N)),
    !.

%   complement_atoms(+Universe, +Names, +TrueAtoms, -Pairs)
%
%   Pairs of Atom-Complement for the atoms of Universe not in TrueAtoms.
complement_atoms(Universe, Names, TrueAtoms, Pairs) :-
    sort(TrueAtoms, True),
    findall(Term-Neg,
            ( member(atom(P, Objs), Universe),
              complement_pair(Names, P, Objs, Term, Neg),
              \+ ord_memberchk(Term, True)
            ),
            Pairs).

complement_pair(names(PredA, NegA, _), P, Objs, Term, Neg) :-
    get_assoc(P, PredA, pred(F, _, _)),
    get_assoc(P, NegA, NF),
    Term =.. [F|Objs],
    Neg =.. [NF|Objs].

static_complement(Names, Term-_) :-
    is_static_atom(Names, Term).

type_facts(ObjectTypes, TypeA, names(_, _, TypeFA), Facts) :-
    findall(Fact,
            ( member(O-T, ObjectTypes),
              type_ancestors(TypeA, T, [T], none, Ts),
              member(Type, Ts),
              get_assoc(Type, TypeFA, F),
              Fact =.. [F, O]
            ),
            Facts0),
    sort(Facts0, Facts).

goal_atom(Names, Lit, Term) :-
    literal_goal(Lit, Names, Term).

literal_goal(lit(Sign, Atom), Names, Term) :-
    empty_assoc(VarA),
    literal_term(lit(Sign, Atom), Names, VarA, Term, _).
literal_goal(eq(Sign, obj(X, _), obj(Y, _), _), _, Term) :-
    (   X == Y
    ->  Holds = (+)
    ;   Holds = (-)
    ),
    (   Holds == Sign
    ->  Term = true
    ;   Term = false
    ).

static_goal_holds(_, _, true) :-
    !.
static_goal_holds(Names, Statics, Goal) :-
    is_static_atom(Names, Goal),
    memberchk(Goal, Statics).

%   Every static relation is also declared a dynamic predicate of the
%   module: pop.pl proves an instance no `<<` clause matches by calling
%   it in the domain module, which must then fail, not raise an existence
%   error.  A static relation with no facts at all (a type with no
%   objects, a static predicate false everywhere) is declared with
%   static/1, as pop.pl asks.
declare_statics(M, names(PredA, NegA, TypeFA), Statics) :-
    findall(F/N, ( gen_assoc(_, PredA, pred(F, static, N))
                 ; gen_assoc(P, NegA, F),
                   gen_assoc(P, PredA, pred(_, static, N))
                 ; gen_assoc(_, TypeFA, F),
                   N = 1
                 ), PIs0),
    sort(PIs0, PIs),
    forall(member(F/N, PIs),
           (   dynamic(M:F/N),
               (   member(S, Statics),
                   functor(S, F, N)
               ->  true
               ;   assertz(M:static(F/N))
               )
           )).

assert_module(M, Decls, Names, Actions, Statics, Universe) :-
    declare_metadata(M),
    forall(member(action(_, A, Ps, Adds, Dels), Actions),
           ( assertz(M:preconditions(A, Ps)),
             forall(member(E, Adds), assertz(M:achieves(A, E))),
             forall(member(E, Dels), assertz(M:deletes(A, E)))
           )),
    forall(member(S, Statics), assertz(M:(S << true))),
    declare_statics(M, Names, Statics),
    Names = names(PredA, _, _),
    assoc_to_list(PredA, PredPairs),
    forall(member(Name-pred(F, Kind, Arity), PredPairs),
           assertz(M:pddl_predicate(Name, Arity, F, Kind))),
    forall(( member(action(Name, A, _, _, _), Actions),
             functor(A, F, Arity)
           ),
           assertz(M:pddl_action_name(F, Arity, Name))),
    forall(( member(atom(P, Objs), Universe),
             complement_pair(Names, P, Objs, Term, Neg)
           ),
           assertz(M:pddl_complement(Term, Neg))),
    assertz(M:pddl_decls(Decls)),
    assertz(M:pddl_compiled).

% The text interface asks these of every compiled domain.
declare_metadata(M) :-
    forall(member(PI, [pddl_predicate/4, pddl_complement/2, pddl_action_name/3,
                       pddl_decls/1, static/1]),
           dynamic(M:PI)).


                 /*******************************
                 *        TEXT INTERFACE        *
                 *******************************/

%!  pddl_state(+Domain, +Text, +Source, -State) is det.
%
%   State is the list of fluents of Domain for a complete state written
%   as PDDL ground atoms, `(on c a) (clear c) (handempty)`: the fluents
%   listed, plus the complement `not-p` of every atom p a negative
%   precondition can ask for and Text does not list.  Static atoms in
%   Text are accepted and left out (they cannot change).  Source (an
%   atom such as `stdin`, or Source:Line) names the text in errors.
%
%   @error error(pddl(Message), pos(File, Line, Col)) for a malformed
%          atom, an unknown predicate or object, or a wrong arity.

pddl_state(Domain, Text, Source, State) :-
    text_literals(Domain, Text, Source, Lits),
    (   member(lit(-, atom(_, _, P)), Lits)
    ->  throw(error(pddl(expected('a ground atom (a state lists true atoms only)', not)), P))
    ;   true
    ),
    domain_names(Domain, Names),
    maplist(goal_atom(Names), Lits, Atoms),
    exclude(is_static_atom(Names), Atoms, Fluents),
    sort(Fluents, True),
    findall(Neg, ( Domain:pddl_complement(Term, Neg),
                   \+ ord_memberchk(Term, True)
                 ), Negs),
    append(Fluents, Negs, State0),
    list_to_set(State0, State).

%!  pddl_goals(+Domain, +Text, +Source, -Goals) is det.
%
%   Goals is the list of goal fluents for PDDL literals such as
%   `(on a b) (not (clear c))`.  A negated goal must be a complement
%   Domain knows (its predicate occurs negated in the domain or goal).
%
%   @error error(pddl(Message), pos(File, Line, Col)).

pddl_goals(Domain, Text, Source, Goals) :-
    text_literals(Domain, Text, Source, Lits),
    domain_names(Domain, Names),
    maplist(text_goal(Domain, Names), Lits, Goals0),
    list_to_set(Goals0, Goals).

text_goal(Domain, Names, Lit, Goal) :-
    (   Lit = lit(-, atom(Pred, _, P)),
        Names = names(_, NegA, _),
        \+ get_assoc(Pred, NegA, _)
    ->  throw(error(pddl(no_complement(Pred)), P))
    ;   goal_atom(Names, Lit, Goal),
        (   Lit = lit(-, _),
            \+ Domain:pddl_complement(_, Goal)
        ->  Lit = lit(-, atom(_, _, P)),
            throw(error(pddl(no_complement(Goal)), P))
        ;   true
        )
    ).

%   text_literals(+Domain, +Text, +Source, -Lits)
%
%   Parse a sequence of ground literals and check them against the
%   domain's predicates and objects.
text_literals(Domain, Text, Source, Lits) :-
    must_be(atom, Domain),
    (   current_predicate(Domain:pddl_compiled/0)
    ->  true
    ;   existence_error(pddl_domain, Domain)
    ),
    text_to_string(Text, String),
    string_codes(String, Codes),
    (   Source = File:Line
    ->  true
    ;   File = Source,
        Line = 1
    ),
    text_items(Codes, pos(File, Line, 1), Items),
    once(phrase(conjuncts(gd, Litss), Items)),
    append(Litss, Lits0),
    exclude(==(true), Lits0, Lits),
    text_decls(Domain, Decls),
    maplist(check_literal(Decls, ground, text), Lits).

text_decls(Domain, Decls) :-
    Domain:pddl_decls(Decls).

domain_names(Domain, names(PredA, NegA, TypeFA)) :-
    findall(Name-pred(F, Kind, Arity), Domain:pddl_predicate(Name, Arity, F, Kind), Ps),
    list_to_assoc(Ps, PredA),
    findall(Name-NF, ( Domain:pddl_complement(Term, Neg),
                       functor(Term, Name, _),
                       functor(Neg, NF, _)
                     ), Ns0),
    sort(Ns0, Ns),
    list_to_assoc(Ns, NegA),
    empty_assoc(TypeFA).

%!  pddl_action_text(+Domain, +Action, -Text) is det.
%
%   Text is Action in the IPC plan format, `(pick-up a)`, lower case.

pddl_action_text(Domain, Action, Text) :-
    functor(Action, F, Arity),
    (   Domain:pddl_action_name(F, Arity, Name)
    ->  true
    ;   Name = F
    ),
    Action =.. [_|Args],
    sexpr_text(Name, Args, Text).

%!  pddl_fluent_text(+Domain, +Fluent, -Text) is det.
%
%   Text is a fluent (or static atom) as PDDL, `(on a b)`; a complement
%   fluent reads `(not (on a b))`.

pddl_fluent_text(Domain, Fluent, Text) :-
    (   Domain:pddl_complement(Atom, Fluent)
    ->  pddl_fluent_text(Domain, Atom, AtomText),
        format(atom(Text), '(not ~w)', [AtomText])
    ;   Fluent =.. [F|Args],
        length(Args, Arity),
        (   Domain:pddl_predicate(Name, Arity, F, _)
        ->  true
        ;   Name = F
        ),
        sexpr_text(Name, Args, Text)
    ).

sexpr_text(Name, Args, Text) :-
    maplist(arg_text, Args, ArgTexts),
    atomic_list_concat([Name|ArgTexts], ' ', Inner),
    format(atom(Text), '(~w)', [Inner]).

arg_text(Arg, Text) :-
    (   var(Arg)
    ->  Text = '?'
    ;   format(atom(Text), '~w', [Arg])
    ).


                 /*******************************
                 *           MESSAGES           *
                 *******************************/

%!  pddl_error_message(+Error, -Message) is semidet.
%
%   Message is the text of a PDDL error, `File:Line:Col: what`.  Fails
%   if Error is not a PDDL error.

pddl_error_message(error(pddl(Msg), pos(F, L, C)), Message) :-
    once(phrase(pddl_message(Msg), Parts)),
    format(string(Head), '~w:~d:~d: ', [F, L, C]),
    parts_string(Parts, Body),
    string_concat(Head, Body, Message).

parts_string(Parts, String) :-
    with_output_to(string(String),
                   forall(member(Fmt-Args, Parts), format(Fmt, Args))).

:- multifile prolog:message//1.

prolog:message(error(pddl(Msg), pos(F, L, C))) -->
    [ '~w:~d:~d: '-[F, L, C] ],
    pddl_message(Msg).

pddl_message(expected(What, Found)) -->
    [ 'expected ~w, found ~w'-[What, Found] ].
pddl_message(unexpected_close) -->
    [ 'unbalanced parentheses: '')'' with no matching ''('''-[] ].
pddl_message(unclosed(pos(_, L, C))) -->
    [ 'unbalanced parentheses: expected '')'' to close the ''('' at ~d:~d, found end of file'-[L, C] ].
pddl_message(unsupported_requirement(Req, declared)) -->
    [ 'unsupported requirement ~w declared (cpop reads :strips, :typing, :negative-preconditions, :equality)'-[Req] ].
pddl_message(unsupported_requirement(Req, used(What))) -->
    [ 'unsupported requirement ~w: ~w is used here (cpop reads :strips, :typing, :negative-preconditions, :equality)'-[Req, What] ].
pddl_message(unknown_requirement(Req)) -->
    [ 'unknown requirement ~w'-[Req] ].
pddl_message(undeclared(Kind, Name)) -->
    [ 'undeclared ~w ~w'-[Kind, Name] ].
pddl_message(arity(Pred, Arity, N, DeclPos)) -->
    [ 'wrong arity: predicate ~w takes ~d argument~a~w, found ~d'-
      [Pred, Arity, Plural, Where, N] ],
    { plural(Arity, Plural),
      decl_where(DeclPos, Where)
    }.
pddl_message(unbound_variable(V, in(Action, Part))) -->
    [ 'variable ?~w in the ~w of action ~w is not one of its :parameters'-[V, Part, Action] ].
pddl_message(duplicate(Kind, Name, pos(_, L, C))) -->
    [ '~w ~w is declared twice (first at ~d:~d)'-[Kind, Name, L, C] ].
pddl_message(builtin_type(T)) -->
    [ 'type ~w is built in and cannot be given a parent'-[T] ].
pddl_message(type_cycle(T)) -->
    [ 'type ~w is its own ancestor'-[T] ].
pddl_message(type_mismatch(Obj, Type, Pred, I, ArgType)) -->
    [ 'object ~w of type ~w cannot be argument ~d of ~w, which takes ~w'-
      [Obj, Type, I, Pred, ArgType] ].
pddl_message(domain_mismatch(Used, Name)) -->
    [ 'problem is for domain ~w, but the domain file defines ~w'-[Used, Name] ].
pddl_message(no_complement(Pred)) -->
    [ 'a negated goal on ~p needs a negative precondition of the domain on it'-[Pred] ].

plural(1, '') :-
    !.
plural(_, s).

decl_where(pos(F, L, C), Where) :-
    !,
    format(atom(Where), ' (declared at ~w:~d:~d)', [F, L, C]).
decl_where(_, '').
