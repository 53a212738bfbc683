/*  The decision cycle (pl/decision.pl) on canned worlds: no simulator,
    no socket, no planner thread. A world is a frame of the wire protocol
    turned into the team frame by perceptions.pl, the planners' answers
    are written out by hand.
*/
:- encoding(utf8).
:- use_module('../pl/decision').
:- use_module('../pl/perceptions', [frame_world/3, world_beliefs/4,
                                    empty_memory/1, team_robot/3]).
:- use_module('../pl/actions', [execute_action/3, drive_to/5]).
:- use_module('../pl/simple', [simple_action/4]).
:- use_module('../pl/goalkeeper', [goalkeeper_intention/3]).
:- use_module('../pl/field_grid', [field_grid_configure/1,
                                   point_to_cell_position/3]).

:- begin_tests(decision, [setup(field_grid_configure(_{length_m:2.2, width_m:1.8}))]).

players(['kiñe'-goalkeeper, epu-defender(0), kula-defender(1),
         meli-attacker(0), kechu-attacker(1)]).

%   Five blue robots in their kick-off places, the ball at Ball, at sim
%   time T.
world(T, Ball, World, Beliefs) :-
    posed_world(T, Ball,
                [0-(-1.0)-0.0-0.0, 1-(-0.6)-(-0.3)-0.0, 2-(-0.6)-0.3-0.0,
                 3-(-0.2)-(-0.3)-0.0, 4-(-0.2)-0.3-0.0],
                World, Beliefs).

%   The same with the blue robots at Poses (Id-X-Y-Theta, at rest; Theta
%   an expression).
posed_world(T, BX-BY, Poses, World, Beliefs) :-
    findall(_{team:"blue", id:Id, x:X, y:Y, theta:Th, vx:0.0, vy:0.0,
              omega:0.0},
            ( member(Id-X-Y-Th0, Poses),
              Th is float(Th0)
            ),
            Robots),
    Frame = _{type:"frame", seq:1, t:T, half:1, play_mode:"play",
              kickoff_team:null, score:_{blue:0, yellow:0},
              ball:_{x:BX, y:BY, vx:0.0, vy:0.0}, robots:Robots,
              events:[]},
    frame_world(Frame, blue, World),
    empty_memory(M0),
    world_beliefs(World, M0, Beliefs, _).

deliberating(Dec) :-
    players(Players),
    make_decision([players(Players), deliberating(true)], Dec).

mate(World, Name, Robot) :-
    once(team_robot(World, Name, Robot)).

command_of(Name, Commands, Source, Wheels) :-
    memberchk(command(_, Name, Source, _, Wheels), Commands).

test(a_team_that_does_not_deliberate_plays_its_fallback) :-
    world(0.5, 0.3-0.1, W, B),
    players(Players),
    make_decision([players(Players)], Dec),
    decision_wheels(W, B, [], W.mates, Dec, _, Commands),
    assertion(length(Commands, 5)),
    forall(member(Name-Role, Players),
           (   simple_action(W, Name, Role, I),
               execute_action(I, W, Wheels),
               assertion(command_of(Name, Commands, reactive, Wheels))
           )).

test(a_fresh_action_is_executed_and_kept_as_the_intention) :-
    world(0.5, 0.3-0.1, W, B),
    deliberating(Dec0),
    mate(W, meli, Meli),
    Move = move(meli, cell(10, 9), cell(11, 9)),
    decision_wheels(W, B, [meli-Move], [Meli], Dec0, Dec1, [C1]),
    execute_action(Move, W, Wheels),
    assertion(C1 == command(3, meli, action, move, Wheels)),
    % the next frame, no answer: the move goes on
    world(1.0, 0.3-0.1, W2, B2),
    decision_wheels(W2, B2, [], [Meli], Dec1, Dec2, [C2]),
    execute_action(Move, W2, Wheels2),
    assertion(C2 == command(3, meli, intention, move, Wheels2)),
    % past the move's time-out: back to the fallback
    intention_timeout(Move, Max),
    T3 is 0.5 + Max + 0.1,
    world(T3, 0.3-0.1, W3, B3),
    decision_wheels(W3, B3, [], [Meli], Dec2, _, [C3]),
    simple_action(W3, meli, attacker(0), I3),
    execute_action(I3, W3, Wheels3),
    functor(I3, Kind3, _),
    assertion(C3 == command(3, meli, fallback, Kind3, Wheels3)).

test(an_achieved_intention_ends) :-
    % meli's move ends in the cell it stands in: achieved
    world(0.5, 0.3-0.1, W, B),
    point_to_cell_position(-0.2, -0.3, Here),
    deliberating(Dec0),
    mate(W, meli, Meli),
    decision_wheels(W, B, [meli-move(meli, cell(9, 8), Here)], [Meli],
                    Dec0, Dec1, _),
    decision_wheels(W, B, [], [Meli], Dec1, _, [C]),
    assertion(C = command(_, meli, fallback, _, _)).

test(a_goal_cell_reached_is_held) :-
    world(0.5, 0.3-0.1, W, B),
    point_to_cell_position(-0.6, -0.3, Here),
    players(Players),
    make_decision([players(Players), deliberating(true),
                   desires([epu-waiting_at(epu, Here)])], Dec),
    mate(W, epu, Epu),
    decision_wheels(W, B, [epu-noop], [Epu], Dec, _, [C]),
    execute_action(block(epu, Here), W, Wheels),
    assertion(C == command(1, epu, hold, block, Wheels)).

test(the_goalkeeper_plays_its_rules_whatever_a_planner_says) :-
    world(0.5, 0.3-0.1, W, B),
    deliberating(Dec),
    mate(W, 'kiñe', Keeper),
    decision_wheels(W, B, ['kiñe'-move('kiñe', cell(2, 12), cell(3, 12))],
                    [Keeper], Dec, _, [C]),
    goalkeeper_intention(W, 'kiñe', I),
    execute_action(I, W, Wheels),
    functor(I, Kind, _),
    assertion(C == command(0, 'kiñe', keeper, Kind, Wheels)).

test(a_team_that_does_not_deliberate_keeps_goal_by_its_fallback) :-
    world(0.5, 0.3-0.1, W, B),
    players(Players),
    make_decision([players(Players)], Dec),
    mate(W, 'kiñe', Keeper),
    decision_wheels(W, B, [], [Keeper], Dec, _, [C]),
    simple_action(W, 'kiñe', goalkeeper, I),
    execute_action(I, W, Wheels),
    functor(I, Kind, _),
    assertion(C == command(0, 'kiñe', reactive, Kind, Wheels)).

test(every_planner_is_posted_its_goal_on_the_first_frame) :-
    world(0.5, 0.3-(-0.3), W, B),
    deliberating(Dec0),
    Planners = [epu, kula, meli, kechu],
    decision_posts(W, B, Planners, Dec0, _, Posts),
    findall(N, member(N-_, Posts), Posted),
    assertion(Posted == Planners),
    forall(member(_-P, Posts),
           assertion(P = percept(_, _))),
    % the chaser's perception has the ball's cell, a defender's does not
    % (a place to stand needs only its own cell)
    memberchk(meli-percept(MeliOwn, MeliGoal), Posts),
    assertion(MeliGoal == carrying(meli, ball)),
    assertion(memberchk(waiting_at(ball, _), MeliOwn)),
    memberchk(epu-percept(EpuOwn, waiting_at(epu, _)), Posts),
    assertion(EpuOwn = [waiting_at(epu, _)]).

%   Every planner posted on World and answered noop with Outcome (kula
%   with KulaOutcome).
all_answered(W, B, KulaOutcome, Dec, Actions) :-
    deliberating(Dec0),
    decision_posts(W, B, [epu, kula, meli, kechu], Dec0, Dec1, _),
    decision_answers([epu-answer(noop, planned), kula-answer(noop, KulaOutcome),
                      meli-answer(noop, planned), kechu-answer(noop, planned)],
                     Dec1, Dec, Actions).

test(a_settled_planner_is_not_posted_again_a_replanning_one_is) :-
    world(0.5, 0.3-0.1, W, B),
    Planners = [epu, kula, meli, kechu],
    all_answered(W, B, replan, Dec2, Actions),
    assertion(Actions == [epu-noop, kula-noop, meli-noop, kechu-noop]),
    decision_posts(W, B, Planners, Dec2, Dec3, Posts),
    assertion(Posts = [kula-percept(_, _)]),
    % a goal added to epu: posted again though nothing changed
    decision_repost(epu, Dec3, Dec4),
    decision_posts(W, B, Planners, Dec4, _, Posts2),
    findall(N, member(N-_, Posts2), Posted2),
    assertion(Posted2 == [epu, kula]).

test(a_moved_ball_is_news_for_every_planner_that_sees_it) :-
    world(0.5, 0.3-0.1, W, B),
    all_answered(W, B, planned, Dec2, _),
    world(0.6, 0.5-0.4, W2, B2),
    decision_posts(W2, B2, [epu, kula, meli, kechu], Dec2, _, Posts),
    assertion(memberchk(meli-_, Posts)).

test(the_fallback_plays_every_robot) :-
    world(0.5, 0.3-0.1, W, _),
    deliberating(Dec),
    fallback_wheels(W, Dec, Commands),
    assertion(length(Commands, 5)),
    forall(member(C, Commands), assertion(C = command(_, _, reactive, _, wheels(_, _)))).

test(bad_world, [error(type_error(dict, nothing))]) :-
    deliberating(Dec),
    decision_posts(nothing, [], [], Dec, _, _).

test(bad_answers, [error(type_error(list, oops))]) :-
    deliberating(Dec),
    decision_answers(oops, Dec, _, _).

test(planner_not_posted_for_its_robots_own_progress) :-
    Goal = carrying(meli, ball),
    Was = [waiting_at(ball, cell(10, 5)), waiting_at(meli, cell(6, 5))],
    Moved = [waiting_at(ball, cell(10, 5)), waiting_at(meli, cell(7, 5))],
    % busy: its own cell changing is the intention under way
    assertion(unchanged_for(meli, [meli], marks([], []), Was-Goal, Moved-Goal)).

test(news_for_a_planner) :-
    Goal = carrying(meli, ball),
    Was = [waiting_at(ball, cell(10, 5)), waiting_at(meli, cell(6, 5))],
    Moved = [waiting_at(ball, cell(10, 5)), waiting_at(meli, cell(7, 5))],
    BallMoved = [waiting_at(ball, cell(11, 5)), waiting_at(meli, cell(7, 5))],
    % not busy, a moved ball, or a new goal
    assertion(\+ unchanged_for(meli, [], marks([meli], []), Was-Goal, Moved-Goal)),
    assertion(\+ unchanged_for(meli, [meli], marks([], []), Was-Goal, BallMoved-Goal)),
    assertion(\+ unchanged_for(meli, [meli], marks([], []), Was-Goal,
                               Was-waiting_at(meli, cell(3, 3)))).

test(settled_or_replanning) :-
    Goal = carrying(meli, ball),
    Was = [waiting_at(ball, cell(10, 5)), waiting_at(meli, cell(6, 5))],
    % settled on an unchanged perception
    assertion(unchanged_for(meli, [], marks([meli], []), Was-Goal, Was-Goal)),
    % a planner whose repair just failed has a fresh plan to search
    assertion(\+ unchanged_for(meli, [meli], marks([], [meli]), Was-Goal, Was-Goal)).

test(a_dribble_moves_the_ball_with_the_carrier) :-
    Carry0 = [carrying(meli, ball), waiting_at(ball, cell(10, 5)),
              waiting_at(meli, cell(9, 5))],
    Carry1 = [carrying(meli, ball), waiting_at(ball, cell(11, 5)),
              waiting_at(meli, cell(10, 5))],
    assertion(unchanged_for(meli, [meli], marks([], []), Carry0-in_goal(ball),
                            Carry1-in_goal(ball))).

%   The goal-area rules (middle league, blue's team frame is the field's):
%   the goal area is x =< -0.95, |y| =< 0.25, the penalty area
%   x =< -0.75, |y| =< 0.4; the keeper kiñe stands in both at (-1.05, 0).

guard_world(Poses, W) :-
    posed_world(0.5, 0.3-0.1, [0-(-1.05)-0.0-0.0|Poses], W, _).

test(a_field_player_in_the_goal_area_drives_out) :-
    % epu at (-1.0, 0.1) facing +x, its wheels backing it into the goal:
    % out up field, a step of 0.05 past the front widened by 0.04:
    % (-0.86, 0.1), straight ahead 0.14 m, beyond the 0.02 m slow
    % radius: the wheels' limit, 1.2 m/s, on both
    guard_world([1-(-1.0)-0.1-0.0, 3-0.5-0.0-0.0], W),
    mate(W, epu, Epu),
    area_guarded_wheels(W, Epu, wheels(-0.5, -0.5), wheels(L, R)),
    assertion(abs(L - 1.2) < 1.0e-6),
    assertion(abs(R - 1.2) < 1.0e-6).

test(a_field_player_about_to_enter_the_goal_area_is_held) :-
    % epu at (-0.85, 0) facing the goal, wheels at 1 m/s: in 0.25 s at half
    % that (at rest, speeding up) at -0.975,
    % inside the area widened by 0.04, the keeper already there; it
    % is in front of the area: it backs off to (-0.8, 0), behind it,
    % backwards at the wheels' limit
    guard_world([1-(-0.85)-0.0-pi, 3-0.5-0.0-0.0], W),
    mate(W, epu, Epu),
    area_guarded_wheels(W, Epu, wheels(1.0, 1.0), Wheels),
    assertion(Wheels == wheels(-1.2, -1.2)),
    % driving away from it (backwards, facing the goal) it goes on
    area_guarded_wheels(W, Epu, wheels(-1.0, -1.0), Away),
    assertion(Away == wheels(-1.0, -1.0)).

test(a_field_player_beside_the_goal_area_steps_up_field) :-
    % epu at the end wall beside the area, (-1.06, 0.33), facing it
    % (-y), wheels at 1 m/s: at 0.205 in 0.25 s, within 0.29; it makes for
    % (-0.86, 0.33), away from the wall, not for its own place
    guard_world([1-(-1.06)-0.33-(-pi/2), 3-0.5-0.0-0.0], W),
    mate(W, epu, Epu),
    area_guarded_wheels(W, Epu, wheels(1.0, 1.0), Wheels),
    drive_to(W, Epu, point(-0.86, 0.33), [avoid(false), slow_radius(0.02)],
             Expected),
    assertion(Wheels == Expected),
    assertion(Wheels \== wheels(0.0, 0.0)).

test(a_fourth_robot_is_held_out_of_the_penalty_area) :-
    % epu and kula in the penalty area with the keeper; meli at
    % (-0.65, 0) facing it, wheels at 1 m/s, would be at -0.775 in 0.25 s:
    % held,
    % backing off to (-0.6, 0) at the wheels' limit
    guard_world([1-(-0.85)-0.3-0.0, 2-(-0.85)-(-0.3)-0.0,
                 3-(-0.65)-0.0-pi], W),
    mate(W, meli, Meli),
    area_guarded_wheels(W, Meli, wheels(1.0, 1.0), Wheels),
    assertion(Wheels == wheels(-1.2, -1.2)),
    % with kula up field, meli is the third: it goes in
    guard_world([1-(-0.85)-0.3-0.0, 2-(-0.5)-(-0.3)-0.0,
                 3-(-0.65)-0.0-pi], W2),
    mate(W2, meli, Meli2),
    area_guarded_wheels(W2, Meli2, wheels(1.0, 1.0), Wheels2),
    assertion(Wheels2 == wheels(1.0, 1.0)).

test(two_robots_arriving_together_are_both_led_out) :-
    % epu in the penalty area; kula and meli at x = -0.73, 0.02 past
    % its edge (within the 0.04 margin), each counting the other: both
    % make for (-0.66, their row), 0.07 m straight ahead, beyond the
    % slow radius: 1.2 m/s
    guard_world([1-(-0.85)-0.3-0.0, 2-(-0.73)-(-0.1)-0.0,
                 3-(-0.73)-0.1-0.0], W),
    forall(member(Name, [kula, meli]),
           (   mate(W, Name, Robot),
               area_guarded_wheels(W, Robot, wheels(-1.0, -1.0),
                                   wheels(L, R)),
               assertion(abs(L - 1.2) < 1.0e-6),
               assertion(abs(R - 1.2) < 1.0e-6)
           )).

test(the_goalkeeper_and_a_team_that_does_not_deliberate_keep_their_wheels) :-
    guard_world([1-(-1.0)-0.1-0.0, 3-0.5-0.0-0.0], W),
    mate(W, 'kiñe', Keeper),
    area_guarded_wheels(W, Keeper, wheels(-0.5, -0.5), KW),
    assertion(KW == wheels(-0.5, -0.5)),
    % epu in the goal area: a deliberating team's command for it drives
    % it out, the fallback of a team without planners plays on
    posted_worlds_commands(W, Deliberating, Reactive),
    mate(W, epu, Epu),
    area_guarded_wheels(W, Epu, Reactive, Out),
    assertion(Deliberating == Out),
    assertion(Reactive \== Out).

posted_worlds_commands(W, DW, RW) :-
    players(Players),
    mate(W, epu, Epu),
    make_decision([players(Players), deliberating(true)], D),
    decision_wheels(W, [], [], [Epu], D, _, [command(_, epu, _, _, DW)]),
    make_decision([players(Players)], R),
    decision_wheels(W, [], [], [Epu], R, _, [command(_, epu, _, _, RW)]).

:- end_tests(decision).
