:- encoding(utf8).
:- use_module('../pl/actions').
:- use_module('../pl/field_grid').
:- use_module('../pl/perceptions', [team_robot/3]).

:- begin_tests(actions, [setup(field_grid_configure(_{length_m:2.2, width_m:1.8}))]).

world(robot(N, I, X, Y, Th), Ball, Opps,
      world{seq:1, t:0.0, mode:play, kickoff:none, score:0-0, events:[],
            ball:Ball, mates:[robot(N, I, X, Y, Th, 0.0, 0.0, 0.0)], opps:Opps}).

within_limits(wheels(L, R)) :-
    max_speed(V),
    float(L), float(R),
    abs(L) =< V + 1.0e-9,
    abs(R) =< V + 1.0e-9.

test(turns_left_towards_a_target_on_its_left) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(goto(kula, 0.0, 0.5), W, wheels(L, R)),
    assertion(R > L).

test(turns_right_towards_a_target_on_its_right) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(goto(kula, 0.3, -0.3), W, wheels(L, R)),
    assertion(L > R).

test(drives_straight_at_a_target_ahead) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(goto(kula, 0.6, 0.0), W, wheels(L, R)),
    assertion(L > 0.5),
    assertion(abs(L - R) < 1.0e-9).

test(backs_up_to_a_target_behind) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(goto(kula, -0.6, 0.0), W, wheels(L, R)),
    assertion(L < -0.5),
    assertion(abs(L - R) < 1.0e-9).

test(stops_at_the_target) :-
    world(robot(kula, 2, 0.2, 0.1, 1.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(goto(kula, 0.2, 0.1), W, Wh),
    assertion(Wh == wheels(0.0, 0.0)).

test(pushes_the_ball_towards_goal_when_behind_it) :-
    world(robot(kula, 2, 0.4, 0.0, 0.0), ball(0.48, 0.0, 0.0, 0.0), [], W),
    execute_action(kick(kula, cell(20, 12), goal), W, wheels(L, R)),
    assertion(L > 0.5),
    assertion(R > 0.5).

test(goes_around_a_ball_it_is_in_front_of) :-
    % robot between the ball and the opponent goal, facing the goal:
    % it must not drive forward towards the goal (would not touch the
    % ball) nor straight back through the ball towards its own goal.
    world(robot(kula, 2, 0.6, 0.0, 0.0), ball(0.5, 0.0, 0.0, 0.0), [], W),
    execute_action(grab(kula, cell(20, 12), cell(19, 12)), W, wheels(L, R)),
    assertion(L \=@= R).

test(meets_a_ball_rolling_at_it) :-
    % the ball rolls at the robot from the opponent's side: the planned
    % grab drives forward to meet it, not back before it
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.0, -1.0, 0.0), [], W),
    execute_action(grab(kula, cell(20, 12), cell(19, 12)), W, wheels(L, R)),
    assertion(L > 0.3),
    assertion(R > 0.3),
    ball_intercept(W, robot(kula, 2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), point(PX, PY)),
    assertion(abs(PX - 0.9*0.5/1.9) < 1.0e-6),   % met after 0.5/1.9 s
    assertion(abs(PY) < 1.0e-9).

test(intercept_of_a_still_ball_is_the_ball) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.3, 0.2, 0.0, 0.0), [], W),
    ball_intercept(W, robot(kula, 2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0), P),
    assertion(P == point(0.3, 0.2)).

test(steps_aside_from_in_front_of_the_ball) :-
    % robot just in front of the ball on the line to the goal, facing its
    % own goal: it must turn aside, not drive straight back through the
    % ball towards its own goal
    world(robot(kula, 2, 0.6, 0.0, 3.14159), ball(0.5, 0.0, 0.0, 0.0), [], W),
    execute_action(shoot(kula), W, wheels(L, R)),
    assertion(abs(L - R) > 0.1).

test(pushes_a_ball_against_the_side_wall_along_it) :-
    % the ball lies against the side wall: there is no room between it
    % and the wall to push it at the goal, so the planned kick drives
    % along the wall through it
    world(robot(kula, 2, 0.3, 0.84, 0.0), ball(0.4, 0.855, 0.0, 0.0), [], W),
    execute_action(kick(kula, cell(20, 23), goal), W, wheels(L, R)),
    assertion(L > 0.5),
    assertion(R > 0.5),
    assertion(abs(L - R) < 0.3).

test(steers_around_an_opponent_in_the_way) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.9, 0.5, 0.0, 0.0),
          [robot(opp(0), 0, 0.2, 0.01, 0.0, 0.0, 0.0, 0.0)], W),
    execute_action(goto(kula, 0.6, 0.0), W, wheels(L, R)),
    assertion(L > R).          % the opponent is slightly left: turn right

test(unknown_robot_stops) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(goto(epu, 0.0, 0.5), W, Wh),
    assertion(Wh == wheels(0.0, 0.0)).

test(unknown_intention, [error(domain_error(intention, dance(kula)))]) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    execute_action(dance(kula), W, _).

%   The original divided by zero when aligned and when both wheels had
%   the same speed: no input on this grid may raise, every output is
%   within the limit.
test(no_arithmetic_error_and_within_limits_on_a_grid) :-
    Coords = [-1.2, -0.5, 0.0, 0.03, 0.5, 1.2],
    Angles = [-3.14159, -1.5, 0.0, 0.7, 3.14159],
    Intentions = [goto(kula, TX, TY), grab(kula, c, c), shoot(kula),
                  push_ball(kula, TX, TY, 0.7), goto_facing(kula, TX, TY, 0.0, 0.0),
                  carry(kula, cell(3, 3), cell(20, 12)), kick(kula, c, goal),
                  move(kula, cell(1, 1), cell(28, 23)), block(kula, cell(5, 5)),
                  pass(kula, c, epu), stop(kula)],
    forall(( member(X, Coords), member(Y, [-0.9, 0.0, 0.9]),
             member(Th, Angles),
             member(BX-BY, [0.0-0.0, X-Y, 1.2-0.9]),
             member(TX-TY, [X-Y, 0.0-0.0, 1.1-0.0]),
             member(I0, Intentions)   % TX, TY bound above
           ),
           (   world(robot(kula, 2, X, Y, Th), ball(BX, BY, 0.3, -0.2), [], W),
               execute_action(I0, W, Wh),
               assertion(within_limits(Wh))
           )).

test(normalize_angle) :-
    normalize_angle(3*pi, A),
    assertion(abs(A - pi) < 1.0e-9),
    normalize_angle(-0.5, B),
    assertion(abs(B + 0.5) < 1.0e-9).

test(an_intention_in_no_world, [error(type_error(dict, nothing))]) :-
    execute_action(stop(kula), nothing, _).

test(a_drive_for_no_robot, [error(type_error(robot, kula))]) :-
    world(robot(kula, 2, 0.0, 0.0, 0.0), ball(0.5, 0.5, 0.0, 0.0), [], W),
    drive_to(W, kula, point(0.0, 0.0), [], _).

%   The penalty kick as the simulator places it (middle league): the
%   ball on the mark 0.375 m before the goal line, the kicker 0.1 m
%   behind it facing the goal, the keeper on its goal line, facing the
%   field turned by KeeperTurn (rad; positive: counter-clockwise).
penalty(T, KeeperTurn, W) :-
    KTh is pi + KeeperTurn,
    world(robot(kula, 4, 0.625, 0.0, 0.0), ball(0.725, 0.0, 0.0, 0.0),
          [robot(opp(0), 0, 1.0625, 0.0, KTh, 0.0, 0.0, 0.0)], W0),
    W = W0.put(t, T).

forget_aim :-
    retractall(actions:shot_aim(_, _)).

kicker_target(W, Target) :-
    once(team_robot(W, kula, Kicker)),
    shot_target(W, Kicker, Target).

%   The keeper turned clockwise drives off towards +y: the far corner
%   is -y, 17 cm off the axis (aim spread 0.425 of the 0.4 m goal). Its
%   forward point, 10 cm ahead, is 8.9 cm from the shot at +0.17 and
%   10.7 cm from the one at -0.17.
test(a_shot_aims_away_from_where_the_keeper_heads, [setup(forget_aim)]) :-
    penalty(0.0, -0.1, W1),
    kicker_target(W1, point(X1, Y1)),
    assertion(X1 =:= 1.1),
    assertion(abs(Y1 + 0.17) < 1.0e-9),
    forget_aim,
    penalty(0.0, 0.1, W2),
    kicker_target(W2, point(_, Y2)),
    assertion(abs(Y2 - 0.17) < 1.0e-9).

%   The strike: the heading error to the line ball -> (1.1, -0.17) is
%   atan2(-0.17, 0.375) = -0.4257 rad, the turn 30 x that = -12.77
%   rad/s, 0.4151 m/s a wheel over the 6.5 cm track; the forward speed
%   gets what the limit leaves: 0.7849 m/s. Wheels 1.2 and 0.3698.
test(a_penalty_is_struck_turning_onto_the_far_corner, [setup(forget_aim)]) :-
    penalty(0.0, -0.1, W),
    execute_action(kick(kula, cell(24, 12), goal), W, wheels(L, R)),
    assertion(abs(L - 1.2) < 1.0e-3),
    assertion(abs(R - 0.3698) < 1.0e-3).

%   Without a ball at its face (25 cm ahead) the kicker lines up
%   behind the ball instead: no turn at the limit of the strike.
test(no_strike_without_the_ball_at_the_face, [setup(forget_aim)]) :-
    penalty(0.0, -0.1, W0),
    W = W0.put(ball, ball(0.875, 0.0, 0.0, 0.0)),
    execute_action(kick(kula, cell(24, 12), goal), W, wheels(L, R)),
    assertion(abs(L - R) < 0.5).

%   The own penalty kick before the ball moves: the kicker at its
%   place turned by KickerTh, the keeper turned by KeeperTurn off
%   facing the field and turning at KeeperOmega rad/s.
own_penalty(KickerTh, KeeperTurn, KeeperOmega, W) :-
    KTh is pi + KeeperTurn,
    world(robot(kula, 4, 0.625, 0.0, KickerTh), ball(0.725, 0.0, 0.0, 0.0),
          [robot(opp(0), 0, 1.0625, 0.0, KTh, 0.0, 0.0, KeeperOmega)], W0),
    W = W0.put(_{mode:penalty_kick, kickoff:own}).

%   The keeper turned counter-clockwise 0.3 rad (more than 0.15) on its
%   line: the clearance would send the shot to +0.17 (as in
%   a_shot_aims_away_from_where_the_keeper_heads), but the kicker has
%   turned 10 degrees to the right already: it keeps that side.
test(a_penalty_strike_keeps_its_side_against_a_keeper_that_turned,
     [setup(forget_aim)]) :-
    Right is -10*pi/180,
    own_penalty(Right, 0.3, 0.0, W),
    kicker_target(W, point(X, Y)),
    assertion(X =:= 1.1),
    assertion(abs(Y + 0.17) < 1.0e-9).

%   The same keeper turned only 0.1 rad but turning at 12 rad/s.
test(a_penalty_strike_keeps_its_side_against_a_keeper_turning,
     [setup(forget_aim)]) :-
    Right is -10*pi/180,
    own_penalty(Right, 0.1, 12.0, W),
    kicker_target(W, point(_, Y)),
    assertion(abs(Y + 0.17) < 1.0e-9).

%   A keeper turned 0.1 rad that does not turn (one that comes out at
%   the ball): the aim follows the clearance, to +0.17.
test(a_penalty_strike_follows_a_keeper_that_does_not_turn,
     [setup(forget_aim)]) :-
    Right is -10*pi/180,
    own_penalty(Right, 0.1, 0.0, W),
    kicker_target(W, point(_, Y)),
    assertion(abs(Y - 0.17) < 1.0e-9).

%   Turned 3 degrees only, the kicker has not begun its strike; and in
%   open play the side is never kept.
test(a_penalty_strike_not_begun_or_in_play_follows_the_clearance,
     [setup(forget_aim)]) :-
    Slight is -3*pi/180,
    own_penalty(Slight, 0.3, 0.0, W1),
    kicker_target(W1, point(_, Y1)),
    assertion(abs(Y1 - 0.17) < 1.0e-9),
    forget_aim,
    Right is -10*pi/180,
    own_penalty(Right, 0.3, 0.0, W2),
    kicker_target(W2.put(mode, play), point(_, Y2)),
    assertion(abs(Y2 - 0.17) < 1.0e-9).

:- end_tests(actions).
