/*  The soccer team at the top level: `swipl pl/soccer.pl` loads the
    framework (pl/cpop.pl) and the team process (team.pl: team_start/2,
    current_plan/2, add_goal/2, team_status/1, team_stop/1, ...), which
    needs the ZeroMQ binding that `make setup` builds in build/lib.
*/

:- prolog_load_context(directory, Dir),
   directory_file_path(Dir, 'cpop.pl', Framework),
   ensure_loaded(Framework).

:- use_module(cpop(team)).

:- initialization(soccer_banner).

soccer_banner :-
    print_message(informational,
                  format("cpop soccer loaded: team_start/2, team_status/1, current_plan/2, \c
                          add_goal/2, team_stop/1.~n\c
                          Start a simulator first, e.g. bin/cpop sim serve --yellow idle, then~n\c
                          ?- team_start(blue, [endpoint('tcp://127.0.0.1:5555')]).", [])).
