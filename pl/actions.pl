:- module(actions,
          [ execute_action/3,           % +Intention, +World, -Wheels
            drive_to/5,                 % +World, +Robot, +Point, +Options, -Wheels
            approach_ball/5,            % +World, +Robot, +Target, +Options, -Wheels
            shot_target/3,              % +World, +Robot, -Point
            ball_lead/3,                % +World, +Robot, -Point
            ball_intercept/3,           % +World, +Robot, -Point
            max_speed/1,                % -MetresPerSecond
            normalize_angle/2           % +Angle0, -Angle
          ]).
:- encoding(utf8).
:- set_prolog_flag(optimise, true).  % compiled arithmetic: every frame counts
:- use_module(library(lists), [member/2, min_list/2]).
:- use_module(library(option), [option/2, option/3]).
:- use_module(library(error), [must_be/2, domain_error/2]).
:- use_module(field_grid, [cell_center/3, field_geometry/2, clamp_to_field/4,
                           centro_arco_contrario/2]).
:- use_module(perceptions, [team_robot/3, robot_name/2, robot_x/2, robot_y/2,
                            robot_theta/2, robot_vx/2, robot_vy/2,
                            robot_omega/2]).

/** <module> Actions: intentions turned into wheel speeds

execute_action/3 is the paper's last step of the controller cycle: an
intention (an action of the soccer domain chosen by a planner, or a
reactive behaviour) becomes the left and right wheel speeds, in m/s, of
one differential-drive robot. Everything is in the team frame (see
field_grid.pl); wheel speeds are the same in any frame, so the command
goes to the simulator unchanged.

The navigation primitives:

    * drive_to/5: go to a point with heading control, forwards or (for
      plain travel) backwards, slowing down near the point, stepping
      around team-mates and opponents in the way;
    * approach_ball/5: get behind the ball on the line from the target
      through the ball, going around the ball when on its wrong side,
      then push through it: carrying, dribbling and kicking are this
      primitive with more or less speed.

The planner's actions on the ball (grab, carry, kick, and a ball that
comes to a player on a move or holding a cell) are executed with more
care than the reactive behaviours, which keep the baseline's aim at
where the ball will be after the trip (ball_lead/3): they go for the
point where the robot meets the ball on its path (ball_intercept/3), so
a ball rolling at the player is met, not backed away from; a ball
against a side wall, with no room behind it to push it at the goal, is
pushed along the wall; and a ball at the robot's face is struck: the
robot turns its face onto the line from the ball to the target while it
drives through, so the ball leaves on that line even when the robot
stood off it (a penalty kick's kicker stands on the goal's axis). The
target is the point of the goal mouth, 3 cm inside a post or its
centre, farthest from every opponent where it stands and where its
heading takes it first (shot_target/3). In the own penalty kick, against
a goalkeeper that turns to slide along its line, the strike keeps the
side it has turned to: following that keeper's sweeping heading would
turn the face back across the ball.

No input gives an arithmetic error: every division is by a constant or
by a distance checked to be positive, and the speeds are scaled, never
divided, to stay within the wheel limit (the original divided by zero
when the robot was aligned with its target and when both wheels had the
same speed).
*/

%!  max_speed(-Speed:float) is det.
%
%   The wheel speed limit of the configured field (m/s).

max_speed(V) :-
    field_geometry(max_wheel_speed_mps, V).

%!  execute_action(+Intention, +World, -Wheels) is det.
%
%   Wheels = wheels(Left, Right) for the robot the Intention names.
%   Intentions: the soccer domain's actions (representation.pl:
%   move(Name, From, To), grab(Name, BallCell, Behind), carry(Name, From,
%   To), kick(Name, Cell, goal), pass(Name, From, Mate), block(Name,
%   Cell)), goalkeeper.pl's keep_goal(Name, X, Y), and the behaviours
%   the reactive strategies use: goto(Name, X, Y),
%   goto_facing(Name, X, Y, FX, FY), push_ball(Name, TX, TY, Speed),
%   shoot(Name), stop(Name). An intention for a robot that is not in the
%   world stops it (wheels(0.0, 0.0)).
%
%   @error type_error(compound, Intention), type_error(dict, World).
%   @error domain_error(intention, I) for an unknown intention.

execute_action(Intention, World, Wheels) :-
    must_be(compound, Intention),
    must_be(dict, World),
    arg(1, Intention, Name),
    (   team_robot(World, Name, Robot)
    ->  intention_wheels(Intention, World, Robot, Wheels)
    ;   Wheels = wheels(0.0, 0.0)
    ).

intention_wheels(move(_, _, To), World, Robot, W) :-
    !,
    cell_center(To, X, Y),
    World.ball = ball(BX, BY, _, _),
    robot_x(Robot, RX),
    robot_y(Robot, RY),
    ball_side_m(Side),
    (   (X - BX)**2 + (Y - BY)**2 < Side**2
    ->  % a move to the ball's side is getting behind it: around the
        % ball, never through it
        intention_wheels(grab(_, _, _), World, Robot, W)
    ;   ball_at_hand(BX, BY, RX, RY)
    ->  % the ball came to a player on its way: take the chance to clear
        % or shoot it rather than let it roll past
        planned_shot(World, Robot, W)
    ;   move_slow_radius_m(SR),
        drive_to(World, Robot, point(X, Y), [slow_radius(SR)], W)
    ).
intention_wheels(grab(_, _, _), World, Robot, W) :-
    !,
    planned_shot(World, Robot, W).
intention_wheels(carry(_, _, _), World, Robot, W) :-
    !,
    % the dribble goes through the ball at the goal mouth's clearest
    % point all the way: a detour to the planned shooting cell gives the
    % opponents time to close in
    planned_shot(World, Robot, W).
intention_wheels(kick(_, _, goal), World, Robot, W) :-
    !,
    planned_shot(World, Robot, W).
intention_wheels(pass(_, _, Mate), World, Robot, W) :-
    !,
    (   team_robot(World, Mate, MateRobot)
    ->  robot_x(MateRobot, MX),
        robot_y(MateRobot, MY),
        robot_vx(MateRobot, MVX),
        robot_vy(MateRobot, MVY),
        pass_lead_s(Lead),
        PX is MX + Lead*MVX,
        PY is MY + Lead*MVY,
        max_speed(V),
        approach_ball(World, Robot, point(PX, PY), [speed(V), intercept(true)], W)
    ;   planned_shot(World, Robot, W)
    ).
intention_wheels(block(_, Cell), World, Robot, W) :-
    !,
    World.ball = ball(BX, BY, _, _),
    robot_x(Robot, RX),
    robot_y(Robot, RY),
    (   ball_at_hand(BX, BY, RX, RY)
    ->  % the ball comes to the blocker: clear it up field
        planned_shot(World, Robot, W)
    ;   cell_center(Cell, X, Y),
        intention_wheels(goto_facing(_, X, Y, BX, BY), World, Robot, W)
    ).
intention_wheels(goto(_, X, Y), World, Robot, W) :-
    !,
    drive_to(World, Robot, point(X, Y), [], W).
intention_wheels(keep_goal(_, X, Y), World, Robot, W) :-
    !,
    % the goalkeeper's place, to the centimetre: nothing steps it aside,
    % and it slows down only for the last few centimetres
    move_slow_radius_m(SR),
    drive_to(World, Robot, point(X, Y),
             [avoid(false), slow_radius(SR), clamp(false)], W).
intention_wheels(goto_facing(_, X, Y, FX, FY), World, Robot, W) :-
    !,
    robot_x(Robot, RX),
    robot_y(Robot, RY),
    robot_theta(Robot, Th),
    arrived_m(Arrived),
    (   (X - RX)**2 + (Y - RY)**2 < Arrived**2
    ->  Want is atan2(FY - RY, FX - RX),
        face(Th, Want, W)
    ;   drive_to(World, Robot, point(X, Y), [], W)
    ).
intention_wheels(push_ball(_, TX, TY, Speed), World, Robot, W) :-
    !,
    approach_ball(World, Robot, point(TX, TY), [speed(Speed)], W).
intention_wheels(shoot(_), World, Robot, W) :-
    !,
    shot_target(World, Robot, T),
    max_speed(V),
    approach_ball(World, Robot, T, [speed(V)], W).
intention_wheels(stop(_), _, _, wheels(0.0, 0.0)) :-
    !.
intention_wheels(I, _, _, _) :-
    domain_error(intention, I).

%   The planner's actions on the ball (grab, carry, kick) go through
%   it at the clearest point of the goal mouth, meeting a ball that
%   comes at the robot where their paths cross (approach_ball/5's
%   intercept(true)) rather than backing away before it.
planned_shot(World, Robot, W) :-
    shot_target(World, Robot, T),
    max_speed(V),
    approach_ball(World, Robot, T,
                  [speed(V), intercept(true), along_walls(true), strike(true)], W).

%   The ball is near enough in front of a robot (on its side towards
%   the opponent goal) for it to go through the ball at the goal.
ball_at_hand(BX, BY, RX, RY) :-
    at_hand_m(Reach),
    (BX - RX)**2 + (BY - RY)**2 < Reach**2,
    RX < BX.

%   Turn in place (bidirectionally: a cube has two usable faces for
%   blocking) towards heading Want.
face(Th, Want, wheels(L, R)) :-
    normalize_angle(Want - Th, A0),
    (   abs(A0) > pi/2
    ->  normalize_angle(A0 - pi, A)
    ;   A = A0
    ),
    turn_in_place_gain(Gain),
    wheels_for(0.0, Gain*A, L, R).

%!  drive_to(+World, +Robot, +Point, +Options, -Wheels) is det.
%
%   Wheel speeds that take Robot to Point = point(X, Y). Options:
%   speed(V) cruise speed (default the limit), slow_radius(M) distance
%   at which it starts slowing down (default 0.15 m), reverse(Bool)
%   whether it may drive backwards (default true), avoid(Bool) steer
%   around other robots (default true), clamp(Bool) keep the point half
%   a robot inside the walls (default true; the goalkeeper's place on
%   its goal line is not).
%
%   @error type_error(dict, World), type_error(robot, Robot),
%   type_error(list, Options).

drive_to(World, Robot, point(TX0, TY0), Options, Wheels) :-
    must_be(dict, World),
    must_be(robot, Robot),
    must_be(list, Options),
    robot_name(Robot, Name),
    robot_x(Robot, X),
    robot_y(Robot, Y),
    robot_theta(Robot, Th),
    (   option(clamp(false), Options)
    ->  TX1 = TX0,
        TY1 = TY0
    ;   clamp_to_field(TX0, TY0, TX1, TY1)
    ),
    (   option(avoid(false), Options)
    ->  TX = TX1, TY = TY1
    ;   avoid_obstacles(World, Name, X, Y, TX1, TY1, TX, TY)
    ),
    max_speed(VMax),
    option(speed(V0), Options, VMax),
    default_slow_radius_m(SR0),
    option(slow_radius(SR), Options, SR0),
    DX is TX - X,
    DY is TY - Y,
    D is sqrt(DX*DX + DY*DY),
    at_target_m(AtTarget),
    (   D < AtTarget
    ->  Wheels = wheels(0.0, 0.0)
    ;   normalize_angle(atan2(DY, DX) - Th, A0),
        reverse_beyond_rad(Reverse),
        (   option(reverse(false), Options)
        ->  Dir = 1.0, A = A0
        ;   abs(A0) > Reverse
        ->  Dir = -1.0,
            normalize_angle(A0 - pi, A)
        ;   Dir = 1.0, A = A0
        ),
        Slow is min(1.0, D/max(SR, AtTarget)),
        % forward speed falls with the cosine of the heading error: 60
        % degrees off, half speed (the square of it, a quarter, left
        % the robots a step behind Rakiduam's to every ball)
        Align is max(0.0, cos(A)),
        V is Dir*V0*Slow*Align,
        heading_gain(Gain),
        Omega is Gain*A,
        wheels_for(V, Omega, L, R),
        Wheels = wheels(L, R)
    ).

%   Linear and angular speed to wheel speeds within the limit; turning
%   keeps priority: the pair is scaled down together, never divided by a
%   difference of speeds.
wheels_for(V, Omega, L, R) :-
    field_geometry(wheel_track_m, Track),
    max_speed(VMax),
    Turn0 is Omega*Track/2,
    Turn is max(-VMax, min(VMax, Turn0)),
    Room is VMax - abs(Turn),
    Lin is max(-Room, min(Room, V)),
    L is float(Lin - Turn),
    R is float(Lin + Turn).

%   Steer around the nearest robot standing within a corridor on the way
%   to the target, passing it on the side away from it.
avoid_obstacles(World, Name, X, Y, TX, TY, AX, AY) :-
    DX is TX - X,
    DY is TY - Y,
    D is sqrt(DX*DX + DY*DY),
    avoid_corridor(MinTrip, Ahead, HalfWidth, Offset),
    (   D > MinTrip,
        UX is DX/D, UY is DY/D,
        findall(Along-Side,
                ( team_robot(World, Other, Obstacle),
                  Other \== Name,
                  robot_x(Obstacle, OX),
                  robot_y(Obstacle, OY),
                  Along is (OX - X)*UX + (OY - Y)*UY,
                  Along > 0.0,
                  Along < min(D, Ahead),
                  Lat is -(OX - X)*UY + (OY - Y)*UX,
                  abs(Lat) < HalfWidth,
                  (   Lat >= 0
                  ->  Side = -1.0
                  ;   Side = 1.0
                  )
                ),
                Obstacles),
        msort(Obstacles, [Along-Side|_])
    ->  Off is Offset*Side,
        WX is X + UX*Along - UY*Off,
        WY is Y + UY*Along + UX*Off,
        clamp_to_field(WX, WY, AX, AY)
    ;   AX = TX,
        AY = TY
    ).

%   The ball's centre lies in front of the robot's face, within
%   strike_reach_m/2 of the robot's centre and strike_face_m/1 of its
%   axis (robot frame).
ball_on_face(X, Y, Th, BX, BY) :-
    in_robot_frame(X, Y, Th, BX, BY, Fwd, Side),
    strike_reach_m(Reach),
    strike_face_m(Face),
    Fwd > 0.0,
    Fwd < Reach,
    abs(Side) < Face.

%   in_robot_frame(+X, +Y, +Th, +PX, +PY, -Fwd, -Side): the point (PX,
%   PY) ahead of and to the left of a robot at (X, Y) heading Th.
in_robot_frame(X, Y, Th, PX, PY, Fwd, Side) :-
    Fwd is (PX - X)*cos(Th) + (PY - Y)*sin(Th),
    Side is -(PX - X)*sin(Th) + (PY - Y)*cos(Th).

%!  approach_ball(+World, +Robot, +Target, +Options, -Wheels) is det.
%
%   Wheel speeds that bring Robot behind the ball on the line from
%   Target = point(X, Y) through the ball and then push the ball towards
%   Target at speed(V) (option; default the limit). A robot on the wrong
%   side of the ball goes around it rather than through it. Where the
%   ball will be is ball_lead/3's guess, or with intercept(true)
%   ball_intercept/3's.

approach_ball(World, Robot, point(GX, GY), Options, Wheels) :-
    must_be(dict, World),
    must_be(robot, Robot),
    must_be(list, Options),
    robot_x(Robot, X),
    robot_y(Robot, Y),
    robot_theta(Robot, Th),
    max_speed(VMax),
    option(speed(Speed), Options, VMax),
    (   option(intercept(true), Options)
    ->  ball_intercept(World, Robot, point(PX, PY))
    ;   ball_lead(World, Robot, point(PX, PY))
    ),
    DGX is GX - PX,
    DGY is GY - PY,
    DG is sqrt(DGX*DGX + DGY*DGY),
    at_target_m(AtTarget),
    (   DG > AtTarget
    ->  UX0 is DGX/DG, UY0 is DGY/DG
    ;   UX0 = 1.0, UY0 = 0.0
    ),
    (   option(along_walls(true), Options)
    ->  wall_direction(PX, PY, UX0, UY0, UX, UY)
    ;   UX = UX0, UY = UY0
    ),
    Along is (X - PX)*UX + (Y - PY)*UY,
    Lat is -(X - PX)*UY + (Y - PY)*UX,
    normalize_angle(atan2(UY, UX) - Th, HeadErr),
    field_geometry(robot_size_m, Behind),
    push_cone(Margin, Lat0, Widening, MaxHeadErr),
    beside_ball_m(Beside),
    (   option(strike(true), Options),
        World.ball = ball(NowX, NowY, _, _),
        ball_on_face(X, Y, Th, NowX, NowY),
        strike_cone_rad(MaxStrikeErr),
        abs(HeadErr) < MaxStrikeErr
    ->  % the ball at the robot's face: turn the face onto the target
        % while driving through, so the ball leaves along the target
        % line even from a robot that stands off it
        strike_gain(StrikeGain),
        Omega is StrikeGain*HeadErr,
        wheels_for(Speed, Omega, L, R),
        Wheels = wheels(L, R)
    ;   Along < -Margin,
        abs(Lat) < Lat0 + Widening*abs(Along),
        abs(HeadErr) < MaxHeadErr
    ->  % behind the ball and facing the target: push through it
        push_through_m(Through),
        AimX is PX + UX*Through,
        AimY is PY + UY*Through,
        drive_to(World, Robot, point(AimX, AimY),
                 [speed(Speed), reverse(false), avoid(false),
                  slow_radius(0.0)], Wheels)
    ;   Along > -Beside
    ->  % beside or ahead of the ball: go around it on the near side;
        % from in front of it, first step aside at the distance it is
        % at, so the way round never cuts through the ball (which would
        % push it back, towards the own goal)
        (   Lat >= 0
        ->  S = 1.0
        ;   S = -1.0
        ),
        go_around(InFront, StepAside, RoundBack, RoundSide),
        (   abs(Lat) < InFront
        ->  Ahead is max(0.0, Along),
            WX is PX + UX*Ahead - UY*S*StepAside,
            WY is PY + UY*Ahead + UX*S*StepAside
        ;   WX is PX - UX*RoundBack - UY*S*RoundSide,
            WY is PY - UY*RoundBack + UX*S*RoundSide
        ),
        drive_to(World, Robot, point(WX, WY),
                 [slow_radius(0.0), avoid(false)], Wheels)
    ;   % behind but off the line: aim at a point on the line, further
        % back the further off the line, so the robot arrives aligned
        line_up_back_per_lateral(PerLat),
        Back is Behind + PerLat*abs(Lat),
        BX is PX - UX*Back,
        BY is PY - UY*Back,
        drive_to(World, Robot, point(BX, BY),
                 [slow_radius(0.0), reverse(false)], Wheels)
    ).

%   A ball against a wall cannot be pushed away from it: there is no
%   room behind it. The push goes along the wall instead, towards the
%   opponent's end along a side wall, away from the own goal along the
%   own end wall.
wall_direction(PX, PY, UX0, UY0, UX, UY) :-
    field_geometry(length, L),
    field_geometry(width, Wd),
    wall_push(Room, Back, Corner),
    (   abs(PY - UY0*Back) > Wd/2 - Room,
        PX < L/2 - Corner              % in a far corner, only the goal's way
    ->  (   UX0 >= 0.0
        ->  UX = 1.0
        ;   UX = -1.0
        ),
        UY = 0.0
    ;   PX - UX0*Back < -L/2 + Room
    ->  UX = 0.0,
        (   PY >= 0.0
        ->  UY = 1.0
        ;   UY = -1.0
        )
    ;   UX = UX0,
        UY = UY0
    ).

%!  ball_lead(+World, +Robot, -Point) is det.
%
%   Where the ball will be when Robot can reach it: the ball's position
%   advanced along its velocity for the time the trip takes at a
%   typical speed (at most half a second), kept inside the field.
%
%   @error type_error(dict, World), type_error(robot, Robot).

ball_lead(World, Robot, point(PX, PY)) :-
    robot_and_ball(World, Robot, X, Y, ball(BX, BY, VX, VY)),
    ball_forecast(Typical, Horizon),
    D is sqrt((BX - X)**2 + (BY - Y)**2),
    T is min(Horizon, D/Typical),
    PX0 is BX + VX*T,
    PY0 is BY + VY*T,
    clamp_to_field(PX0, PY0, PX, PY).

%!  ball_intercept(+World, +Robot, -Point) is det.
%
%   Where Robot meets the ball: the first point of the ball's path
%   (its velocity extended, at most half a second ahead) that the robot
%   reaches as soon as the ball at a typical speed of 0.9 m/s, kept
%   inside the field. Unlike ball_lead/3, a ball rolling at the robot is
%   met in front of it, not chased back towards the robot's own goal.
%
%   @error type_error(dict, World), type_error(robot, Robot).

ball_intercept(World, Robot, point(PX, PY)) :-
    robot_and_ball(World, Robot, X, Y, ball(BX, BY, VX, VY)),
    ball_forecast(S, Horizon),
    DX is BX - X,
    DY is BY - Y,
    % |D + V t| = S t: A t^2 + 2 B t + C = 0
    A is VX*VX + VY*VY - S*S,
    B is DX*VX + DY*VY,
    C is DX*DX + DY*DY,
    Disc is B*B - A*C,
    (   abs(A) > 1.0e-6,
        Disc >= 0.0,
        Sq is sqrt(Disc),
        T1 is (-B - Sq)/A,
        T2 is (-B + Sq)/A,
        smallest_positive(T1, T2, T0)
    ->  T is min(Horizon, T0)
    ;   T is min(Horizon, sqrt(C)/S)
    ),
    PX0 is BX + VX*T,
    PY0 is BY + VY*T,
    clamp_to_field(PX0, PY0, PX, PY).

%   The checked arguments of a forecast: Robot's position and the ball.
robot_and_ball(World, Robot, X, Y, Ball) :-
    must_be(dict, World),
    must_be(robot, Robot),
    robot_x(Robot, X),
    robot_y(Robot, Y),
    Ball = World.ball.

smallest_positive(T1, T2, T) :-
    (   T1 > 0.0, T2 > 0.0
    ->  T is min(T1, T2)
    ;   T1 > 0.0
    ->  T = T1
    ;   T2 > 0.0,
        T = T2
    ).

%   The last aim worked out, for the situation Key: every player of a
%   team that goes for the ball in a frame aims at the same point.
:- thread_local shot_aim/2.

%!  shot_target(+World, +Robot, -Point) is det.
%
%   The point of the opponent goal mouth to shoot at: of three aim
%   points across the goal, the one farthest from every opponent's line
%   of defence (its distance to the segment ball -> aim point), an
%   opponent counted where it stands and where it gets first along its
%   heading (reach_along_heading_m/1). The own penalty kick, once
%   begun against a goalkeeper that turns to slide along its line,
%   keeps its side: a kicker with the ball just ahead (where its face,
%   turning, meets it) and turned off the line to the goal's centre by
%   more than strike_commit_rad/1 shoots at the aim point on the side it
%   turned to, whatever the keeper does in the tenth of a second the
%   strike takes.
%
%   @error type_error(dict, World).
%   @error type_error(robot, Robot).

shot_target(World, Robot, point(GX, AY)) :-
    must_be(dict, World),
    must_be(robot, Robot),
    centro_arco_contrario(_, point(GX, GY)),
    field_geometry(goal_width_m, GW),
    aim_spread(Spread),
    Off is GW*Spread,
    World.ball = ball(BX, BY, _, _),
    (   penalty_strike_side(World, Robot, point(GX, GY), Side)
    ->  AY is GY + Side*Off
    ;   Key = aim(GX, GY, GW, BX, BY, World.opps),
        (   shot_aim(Key0, AY0),
            Key0 == Key
        ->  AY = AY0
        ;   findall(Clear-Yi,
                    ( member(K, [0.0, 1.0, -1.0]),
                      Yi is GY + K*Off,
                      clearance(World, BX, BY, GX, Yi, Clear)
                    ),
                    Cands),
            msort(Cands, Sorted),
            last_pair(Sorted, _-AY),
            retractall(shot_aim(_, _)),
            assertz(shot_aim(Key, AY))
        )
    ).

%   penalty_strike_side(+World, +Robot, +GoalCentre, -Side): in the own
%   penalty kick, Robot strikes turned to the left (Side 1.0) or the
%   right (-1.0) of the line from the ball to the goal's centre.
penalty_strike_side(World, Robot, point(GX, GY), Side) :-
    World.mode == penalty_kick,
    World.kickoff == own,
    World.ball = ball(BX, BY, _, _),
    robot_x(Robot, X),
    robot_y(Robot, Y),
    robot_theta(Robot, Th),
    in_robot_frame(X, Y, Th, BX, BY, Fwd, Lat),
    strike_reach_m(Reach),
    field_geometry(robot_size_m, Size),
    field_geometry(ball_radius_m, BR),
    Fwd > 0.0,
    Fwd < Reach,
    abs(Lat) < Size/2 + BR,
    normalize_angle(Th - atan2(GY - BY, GX - BX), Turned),
    strike_commit_rad(Commit),
    abs(Turned) > Commit,
    Side is sign(Turned),
    keeper_turning(World, point(GX, GY)).

%   The opponent nearest the centre of its goal turns or has turned
%   (keeper_turn/2).
keeper_turning(World, point(GX, GY)) :-
    findall(D-Opp,
            ( member(Opp, World.opps),
              robot_x(Opp, OX),
              robot_y(Opp, OY),
              D is (OX - GX)**2 + (OY - GY)**2
            ),
            Pairs),
    keysort(Pairs, [_-Keeper|_]),
    robot_omega(Keeper, Omega),
    robot_theta(Keeper, Th),
    normalize_angle(Th, A),
    OffAxis is min(abs(A), pi - abs(A)),
    keeper_turn(Rate, Turned),
    (   abs(Omega) > Rate
    ->  true
    ;   OffAxis > Turned
    ).

last_pair([P], P) :- !.
last_pair([_|Ps], P) :-
    last_pair(Ps, P).

clearance(World, BX, BY, GX, GY, Clear) :-
    reach_along_heading_m(Reach),
    findall(D,
            ( member(Opp, World.opps),
              robot_x(Opp, OX0),
              robot_y(Opp, OY0),
              robot_theta(Opp, OTh),
              AX is Reach*cos(OTh),
              AY is Reach*sin(OTh),
              member(K, [0.0, 1.0, -1.0]),
              OX is OX0 + K*AX,
              OY is OY0 + K*AY,
              segment_distance(BX, BY, GX, GY, OX, OY, D)
            ),
            Ds),
    open_goal_clearance_m(Open),
    (   Ds == []
    ->  Clear = Open
    ;   min_list(Ds, Clear0),
        Clear is min(Open, Clear0)
    ).

segment_distance(AX, AY, BX, BY, PX, PY, D) :-
    VX is BX - AX,
    VY is BY - AY,
    L2 is VX*VX + VY*VY,
    (   L2 > 1.0e-9
    ->  T is max(0.0, min(1.0, ((PX - AX)*VX + (PY - AY)*VY)/L2))
    ;   T = 0.0
    ),
    D is sqrt((AX + T*VX - PX)**2 + (AY + T*VY - PY)**2).

%!  normalize_angle(+Angle0, -Angle) is det.
%
%   Angle0 (an evaluable expression, radians) brought into (-pi, pi].

normalize_angle(A0, A) :-
    A1 is A0,
    A is atan2(sin(A1), cos(A1)).

                 /*******************************
                 *    THE SKILLS' CONSTANTS     *
                 *******************************/

%   Metres unless the name says otherwise. The robot is a 7.5 cm cube
%   (robot_size_m), the ball 4.27 cm across, the wheels' limit 1.2 m/s.

%   drive_to/5: closer than 1 cm to its point a robot stops, half of
%   what it covers in one frame at the limit (1.2 m/s over 1/60 s is
%   2 cm): a finer tolerance would be overshot frame after frame; by
%   default it starts slowing down 15 cm out, two robot lengths, which
%   at the limit it covers in an eighth of a second. A target direction
%   is also only taken from points farther than 1 cm.
at_target_m(0.01).
default_slow_radius_m(0.15).

%   drive_to/5 drives backwards to a point more than 0.3 rad (17
%   degrees) beyond square behind it: hysteresis, so a point about
%   square to the side does not flip the direction every frame.
reverse_beyond_rad(V) :-
    V is pi/2 + 0.3.

%   Heading gains (rad/s per rad of heading error): 8 while driving
%   turns the robot to its course within a few frames without
%   overshooting at the limit speed; 10 when turning in place, where
%   no forward speed shares the wheels' limit.
heading_gain(8.0).
turn_in_place_gain(10.0).

%   avoid_obstacles/8: a robot farther than MinTrip (5 cm) from its
%   point looks for an obstacle standing within Ahead (35 cm, about
%   a third of a second at the limit) along its way and within
%   HalfWidth (10 cm: a robot's half width, 3.75 cm, plus another's,
%   plus 2.5 cm to spare) of it, and passes it Offset (13 cm) to the
%   side: the two robots' widths apart, centre to centre, with 5.5 cm
%   to spare.
avoid_corridor(0.05, 0.35, 0.1, 0.13).

%   approach_ball/5, behind the ball: a robot more than Margin (2 cm,
%   the ball's radius) behind it, within Lat0 (2.5 cm, a third of the
%   robot's face) of the line to the target at the ball, a cone that
%   widens by Widening (0.15 m per metre, 8.5 degrees) further back,
%   and facing the target within MaxHeadErr (0.6 rad, 34 degrees: the
%   ball still leaves the robot's face forwards), pushes through it.
push_cone(0.02, 0.025, 0.15, 0.6).

%   With strike(true), a ball whose centre is at most 11 cm ahead of
%   the robot's centre (a 4 cm gap between face and ball) and within
%   3 cm of its axis (the face is 7.5 cm wide) is struck: the robot
%   drives at full speed while it turns its face onto the line from the
%   ball to the target, at 30 rad/s per rad of error (a 25 degree turn
%   in three frames), as long as that line is within 45 degrees of its
%   heading. In the simulator a ball on the penalty mark, struck so
%   from the kicker's place kick pose, crosses the goal line 16-17 cm
%   off the goal's axis for an aim 16 cm off, at 1.2 m/s; the push
%   below (gain 8 towards a point 25 cm beyond the ball) sends it 4 cm
%   off, at the goalkeeper.
strike_reach_m(0.11).
strike_face_m(0.03).
strike_gain(30.0).
strike_cone_rad(V) :-
    V is pi/4.
%   A penalty strike turned more than 5 degrees off the goal's centre
%   is committed to that side: the aim that flips as a goalkeeper turns
%   on its line would swing the face back across the ball and send it
%   off slowly, into the keeper.
strike_commit_rad(V) :-
    V is 5*pi/180.
%   ... when the goalkeeper turns faster than 8 rad/s or has turned more
%   than 0.15 rad (9 degrees) off the goal's axis, either face forward.
%   A keeper that slides along its line turns to face along it as the
%   kick begins (11-14 rad/s in the simulator), and as its heading
%   sweeps round, the clearance of the two sides
%   (reach_along_heading_m/1) swings from one to the other. A keeper
%   that comes out at the ball does not turn (Rakiduam 2007's: 0.09 rad
%   in one frame at 6 rad/s): its clearance is still followed.
keeper_turn(8.0, 0.15).

%   It aims 25 cm beyond the ball while pushing: far enough that the
%   heading does not swing as the robot reaches the ball.
push_through_m(0.25).

%   A robot less than 6 cm behind the ball's centre (half a robot,
%   3.75 cm, plus the ball's radius) is beside or in front of it.
beside_ball_m(0.06).

%   Going round the ball: a robot in front of it within InFront (12
%   cm) of the line first steps StepAside (16 cm) to the side at its
%   own distance along the line, clear of the ball by more than a robot
%   length; beside the ball it makes for a point RoundBack (10 cm)
%   behind the ball and RoundSide (12 cm) to its side, from where the
%   last arc brings it onto the line.
go_around(0.12, 0.16, 0.10, 0.12).

%   Off the line behind the ball, the point aimed at lies one robot
%   length behind the ball plus 0.6 m per metre off the line: the robot
%   turns onto the line before it reaches the ball, instead of meeting
%   it at an angle.
line_up_back_per_lateral(0.6).

%   wall_direction/6: a ball within Room (5 cm, half a robot plus a
%   centimetre) of a wall from the point Back (9 cm, a robot length and
%   the ball's radius) behind it has no room to be pushed from behind;
%   along a side wall but within Corner (15 cm) of the opponent's end
%   wall it is still pushed at the goal.
wall_push(0.05, 0.09, 0.15).

%   ball_lead/3, ball_intercept/3: a robot covers the field at a
%   typical 0.9 m/s (three quarters of the limit: turning and
%   accelerating take the rest), and the ball's path is extended at
%   most half a second: the simulator's ball slows too much for a
%   straight-line guess further ahead.
ball_forecast(0.9, 0.5).

%   A move whose end cell's centre lies within 15 cm of the ball (two
%   robot lengths) is getting behind the ball: it goes round it. It
%   slows down only within 5 cm of the cell's centre, two thirds of a
%   cell, since the next move's cell follows at once.
ball_side_m(0.15).
move_slow_radius_m(0.05).

%   A ball within 40 cm ahead (towards the opponent goal) of a robot
%   moving or holding its cell is at hand: going for it takes less than
%   half a second, less than it takes an opponent from farther off.
at_hand_m(0.40).

%   goto_facing: within 3 cm of its point a robot turns to face where
%   it was told, rather than chase the last centimetres.
arrived_m(0.03).

%   A pass goes to where the mate will be in 0.3 s: about the ball's
%   time over a typical pass of 30 cm at its speed off a push.
pass_lead_s(0.3).

%   The shot's aim points lie at 0 and +-42.5 % of the goal width from
%   the goal's centre: 3 cm inside the posts of the 0.4 m goal, the
%   ball's edge 1 cm inside them. From the penalty mark that is a
%   24 degree turn of the strike; Rakiduam 2007's goalkeeper, which
%   comes out at a ball in its penalty area, stopped most strikes of
%   17-22 degrees (aims 12-16 cm off the axis). A goal mouth with no
%   opponent in front of it counts as 10 m clear, farther than any
%   field's diagonal.
aim_spread(0.425).
%   An opponent stands in the way of a shot from where it is and from
%   where it gets first: a differential-drive robot moves along its
%   heading, forwards or backwards, and covers 10 cm that way in the
%   quarter second a shot takes to the goal from the penalty mark,
%   while it must turn before it moves sideways.
reach_along_heading_m(0.1).
open_goal_clearance_m(10.0).
