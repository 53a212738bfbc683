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
:- use_module(library(error), [domain_error/2]).
:- use_module(field_grid, [cell_center/3, field_geometry/2, clamp_to_field/4,
                           centro_arco_contrario/2]).
:- use_module(perceptions, [team_robot/3]).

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
where the ball will be after the trip (ball_lead/3): they go for the point where the robot meets the ball on its
path (ball_intercept/3), so a ball rolling at the player is met, not
backed away from; and a ball against a side wall, with no room behind
it to push it at the goal, is pushed along the wall.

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
    geo(max_wheel_speed_mps, 1.2, V).

geo(Key, Default, V) :-
    (   field_geometry(Key, V0)
    ->  V = V0
    ;   V = Default
    ).

%!  execute_action(+Intention, +World, -Wheels) is det.
%
%   Wheels = wheels(Left, Right) for the robot the Intention names.
%   Intentions: the soccer domain's actions (representation.pl:
%   move(Name, From, To), grab(Name, BallCell, Behind), carry(Name, From,
%   To), kick(Name, Cell, goal), pass(Name, From, Mate), block(Name,
%   Cell)), and the behaviours reactive.pl uses: goto(Name, X, Y),
%   goto_facing(Name, X, Y, FX, FY), push_ball(Name, TX, TY, Speed),
%   shoot(Name), stop(Name). An intention for a robot that is not in the
%   world stops it (wheels(0.0, 0.0)).
%
%   @error domain_error(intention, I) for an unknown intention.

execute_action(Intention, World, Wheels) :-
    arg(1, Intention, Name),
    (   team_robot(World, Name, Robot)
    ->  intention_wheels(Intention, World, Robot, Wheels)
    ;   Wheels = wheels(0.0, 0.0)
    ).

intention_wheels(move(_, _, To), World, Robot, W) :-
    !,
    cell_center(To, X, Y),
    World.ball = ball(BX, BY, _, _),
    Robot = robot(_, _, RX, RY, _, _, _, _),
    (   (X - BX)**2 + (Y - BY)**2 < 0.15**2
    ->  % a move to the ball's side is getting behind it: around the
        % ball, never through it
        intention_wheels(grab(_, _, _), World, Robot, W)
    ;   ball_at_hand(BX, BY, RX, RY)
    ->  % the ball came to a player on its way: take the chance to clear
        % or shoot it rather than let it roll past
        planned_shot(World, Robot, W)
    ;   drive_to(World, Robot, point(X, Y), [slow_radius(0.05)], W)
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
    (   team_robot(World, Mate, robot(_, _, MX, MY, _, MVX, MVY, _))
    ->  PX is MX + 0.3*MVX,
        PY is MY + 0.3*MVY,
        max_speed(V),
        approach_ball(World, Robot, point(PX, PY), [speed(V), intercept(true)], W)
    ;   planned_shot(World, Robot, W)
    ).
intention_wheels(block(_, Cell), World, Robot, W) :-
    !,
    World.ball = ball(BX, BY, _, _),
    Robot = robot(_, _, RX, RY, _, _, _, _),
    (   ball_at_hand(BX, BY, RX, RY)
    ->  % the ball comes to the blocker: clear it up field
        planned_shot(World, Robot, W)
    ;   cell_center(Cell, X, Y),
        intention_wheels(goto_facing(_, X, Y, BX, BY), World, Robot, W)
    ).
intention_wheels(goto(_, X, Y), World, Robot, W) :-
    !,
    drive_to(World, Robot, point(X, Y), [], W).
intention_wheels(goto_facing(_, X, Y, FX, FY), World, Robot, W) :-
    !,
    Robot = robot(_, _, RX, RY, Th, _, _, _),
    (   (X - RX)**2 + (Y - RY)**2 < 0.03**2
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
    approach_ball(World, Robot, T, [speed(V), intercept(true), along_walls(true)], W).

%   The ball is near enough in front of a robot (on its side towards
%   the opponent goal) for it to go through the ball at the goal.
ball_at_hand(BX, BY, RX, RY) :-
    (BX - RX)**2 + (BY - RY)**2 < 0.40**2,
    RX < BX.

%   Turn in place (bidirectionally: a cube has two usable faces for
%   blocking) towards heading Want.
face(Th, Want, wheels(L, R)) :-
    normalize_angle(Want - Th, A0),
    (   abs(A0) > pi/2
    ->  normalize_angle(A0 - pi, A)
    ;   A = A0
    ),
    wheels_for(0.0, 10.0*A, L, R).

%!  drive_to(+World, +Robot, +Point, +Options, -Wheels) is det.
%
%   Wheel speeds that take Robot to Point = point(X, Y). Options:
%   speed(V) cruise speed (default the limit), slow_radius(M) distance
%   at which it starts slowing down (default 0.15 m), reverse(Bool)
%   whether it may drive backwards (default true), avoid(Bool) steer
%   around other robots (default true).

drive_to(World, Robot, point(TX0, TY0), Options, Wheels) :-
    Robot = robot(Name, _, X, Y, Th, _, _, _),
    clamp_to_field(TX0, TY0, TX1, TY1),
    (   option(avoid(false), Options)
    ->  TX = TX1, TY = TY1
    ;   avoid_obstacles(World, Name, X, Y, TX1, TY1, TX, TY)
    ),
    max_speed(VMax),
    option(speed(V0), Options, VMax),
    option(slow_radius(SR), Options, 0.15),
    DX is TX - X,
    DY is TY - Y,
    D is sqrt(DX*DX + DY*DY),
    (   D < 0.01
    ->  Wheels = wheels(0.0, 0.0)
    ;   normalize_angle(atan2(DY, DX) - Th, A0),
        (   option(reverse(false), Options)
        ->  Dir = 1.0, A = A0
        ;   abs(A0) > pi/2 + 0.3
        ->  Dir = -1.0,
            normalize_angle(A0 - pi, A)
        ;   Dir = 1.0, A = A0
        ),
        Slow is min(1.0, D/max(SR, 0.01)),
        Align is max(0.0, cos(A))**2,
        V is Dir*V0*Slow*Align,
        Omega is 8.0*A,
        wheels_for(V, Omega, L, R),
        Wheels = wheels(L, R)
    ).

%   Linear and angular speed to wheel speeds within the limit; turning
%   keeps priority: the pair is scaled down together, never divided by a
%   difference of speeds.
wheels_for(V, Omega, L, R) :-
    geo(wheel_track_m, 0.065, Track),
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
    (   D > 0.05,
        UX is DX/D, UY is DY/D,
        findall(Along-Side,
                ( team_robot(World, Other, robot(Other, _, OX, OY, _, _, _, _)),
                  Other \== Name,
                  Along is (OX - X)*UX + (OY - Y)*UY,
                  Along > 0.0,
                  Along < min(D, 0.35),
                  Lat is -(OX - X)*UY + (OY - Y)*UX,
                  abs(Lat) < 0.1,
                  (   Lat >= 0
                  ->  Side = -1.0
                  ;   Side = 1.0
                  )
                ),
                Obstacles),
        msort(Obstacles, [Along-Side|_])
    ->  Off is 0.13*Side,
        WX is X + UX*Along - UY*Off,
        WY is Y + UY*Along + UX*Off,
        clamp_to_field(WX, WY, AX, AY)
    ;   AX = TX,
        AY = TY
    ).

%!  approach_ball(+World, +Robot, +Target, +Options, -Wheels) is det.
%
%   Wheel speeds that bring Robot behind the ball on the line from
%   Target = point(X, Y) through the ball and then push the ball towards
%   Target at speed(V) (option; default the limit). A robot on the wrong
%   side of the ball goes around it rather than through it. Where the
%   ball will be is ball_lead/3's guess, or with intercept(true)
%   ball_intercept/3's.

approach_ball(World, Robot, point(GX, GY), Options, Wheels) :-
    Robot = robot(_, _, X, Y, Th, _, _, _),
    max_speed(VMax),
    option(speed(Speed), Options, VMax),
    (   option(intercept(true), Options)
    ->  ball_intercept(World, Robot, point(PX, PY))
    ;   ball_lead(World, Robot, point(PX, PY))
    ),
    DGX is GX - PX,
    DGY is GY - PY,
    DG is sqrt(DGX*DGX + DGY*DGY),
    (   DG > 0.01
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
    Behind = 0.075,
    (   Along < -0.02,
        abs(Lat) < 0.025 + 0.15*abs(Along),
        abs(HeadErr) < 0.6
    ->  % behind the ball and facing the target: push through it
        AimX is PX + UX*0.25,
        AimY is PY + UY*0.25,
        drive_to(World, Robot, point(AimX, AimY),
                 [speed(Speed), reverse(false), avoid(false),
                  slow_radius(0.0)], Wheels)
    ;   Along > -0.06
    ->  % beside or ahead of the ball: go around it on the near side;
        % from in front of it, first step aside at the distance it is
        % at, so the way round never cuts through the ball (which would
        % push it back, towards the own goal)
        (   Lat >= 0
        ->  S = 1.0
        ;   S = -1.0
        ),
        (   abs(Lat) < 0.12
        ->  Ahead is max(0.0, Along),
            WX is PX + UX*Ahead - UY*S*0.16,
            WY is PY + UY*Ahead + UX*S*0.16
        ;   WX is PX - UX*0.10 - UY*S*0.12,
            WY is PY - UY*0.10 + UX*S*0.12
        ),
        drive_to(World, Robot, point(WX, WY),
                 [slow_radius(0.0), avoid(false)], Wheels)
    ;   % behind but off the line: aim at a point on the line, further
        % back the further off the line, so the robot arrives aligned
        Back is Behind + 0.6*abs(Lat),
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
    geo(length, 2.2, L),
    geo(width, 1.8, Wd),
    Room = 0.05,
    Back = 0.09,
    (   abs(PY - UY0*Back) > Wd/2 - Room,
        PX < L/2 - 0.15                % in a far corner, only the goal's way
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

ball_lead(World, robot(_, _, X, Y, _, _, _, _), point(PX, PY)) :-
    World.ball = ball(BX, BY, VX, VY),
    D is sqrt((BX - X)**2 + (BY - Y)**2),
    T is min(0.5, D/0.9),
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

ball_intercept(World, robot(_, _, X, Y, _, _, _, _), point(PX, PY)) :-
    World.ball = ball(BX, BY, VX, VY),
    S = 0.9,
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
    ->  T is min(0.5, T0)
    ;   T is min(0.5, sqrt(C)/S)
    ),
    PX0 is BX + VX*T,
    PY0 is BY + VY*T,
    clamp_to_field(PX0, PY0, PX, PY).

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
%   of defence (its distance to the segment ball -> aim point).

shot_target(World, _Robot, point(GX, AY)) :-
    centro_arco_contrario(_, point(GX, GY)),
    geo(goal_width_m, 0.4, GW),
    World.ball = ball(BX, BY, _, _),
    Key = aim(GX, GY, GW, BX, BY, World.opps),
    (   shot_aim(Key0, AY0),
        Key0 == Key
    ->  AY = AY0
    ;   Off is GW*0.3,
        findall(Clear-Yi,
                ( member(K, [0.0, 1.0, -1.0]),
                  Yi is GY + K*Off,
                  clearance(World, BX, BY, GX, Yi, Clear)
                ),
                Cands),
        msort(Cands, Sorted),
        last_pair(Sorted, _-AY),
        retractall(shot_aim(_, _)),
        assertz(shot_aim(Key, AY))
    ).

last_pair([P], P) :- !.
last_pair([_|Ps], P) :-
    last_pair(Ps, P).

clearance(World, BX, BY, GX, GY, Clear) :-
    findall(D,
            ( member(robot(_, _, OX, OY, _, _, _, _), World.opps),
              segment_distance(BX, BY, GX, GY, OX, OY, D)
            ),
            Ds),
    (   Ds == []
    ->  Clear = 10.0
    ;   min_list(Ds, Clear0),
        Clear is min(10.0, Clear0)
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
