:- module(raises, [raises/2]).             % :Goal, +Error

/** <module> An assertion that an exception is raised

`assertion(raises(Goal, error(existence_error(planner, p), _)))` holds
only when Goal throws an exception that the given term subsumes: a Goal
that succeeds, fails or throws something else makes it false, and says
what happened instead.  (Catching into a variable and then asserting it
by unification does not: it passes when Goal succeeds, leaving the
variable unbound; scripts/check_tests.pl finds that pattern.)
*/

:- meta_predicate raises(0, +).

%!  raises(:Goal, +Error) is semidet.
%
%   Goal, run once, throws an exception that Error subsumes.
raises(Goal, Error) :-
    catch(( once(Goal)
          ->  Outcome = succeeded
          ;   Outcome = failed
          ),
          Caught,
          Outcome = threw(Caught)),
    (   Outcome = threw(Thrown),
        subsumes_term(Error, Thrown)
    ->  true
    ;   print_message(error, format("expected ~p to be raised, but ~p",
                                    [Error, Outcome])),
        fail
    ).
