:- begin_tests(runner).

% The runner itself: it finds this file and the plunit machinery works.
test(arithmetic) :-
    X is 2 + 3,
    assertion(X == 5).

:- end_tests(runner).
