:- module(decision,
          [ make_decision/2,            % +Fields, -Decision
            decision_players/2,         % +Decision, -Players
            decision_deliberating/2,    % +Decision, -Bool
            decision_posts/6,           % +World, +Beliefs, +Planners, +Decision0, -Decision, -Posts
            decision_repost/3,          % +Name, +Decision0, -Decision
            decision_answers/4,         % +Answers, +Decision0, -Decision, -Actions
            decision_wheels/7,          % +World, +Beliefs, +Actions, +Robots, +Decision0, -Decision, -Commands
            fallback_wheels/3,          % +World, +Decision, -Commands
            decision_frame/3,           % +Frame, +Decision0, -Decision
            decision_sent/3,            % +Wheels, +Decision0, -Decision
            unchanged_for/5,            % +Name, +Busy, +Marks, +Posted, +Now
            area_guarded_wheels/4,      % +World, +Robot, +Wheels0, -Wheels
            intention_timeout/2         % ?Action, -Seconds
          ]).
:- encoding(utf8).
:- set_prolog_flag(optimise, true).  % compiled arithmetic: every frame counts
:- use_module(library(lists), [member/2, reverse/2, selectchk/3]).
:- use_module(library(apply), [foldl/4, foldl/6, include/3, exclude/3]).
:- use_module(library(aggregate), [aggregate_all/3]).
:- use_module(library(error), [must_be/2]).
:- use_module(library(record), [(record)/1, op(_, _, record)]).
:- use_module(goalgen, [team_desires/5, steady_desires/4,
                         area_limited_desires/4]).
:- use_module(simple, [simple_action/4]).
:- use_module(reactive, [rakiduam_step/4, rakiduam_wheels/2,
                         rakiduam_commanded/3]).
:- use_module(actions, [execute_action/3, drive_to/5]).
:- use_module(field_grid, [own_area_box/3, in_own_box/4]).
:- use_module(goalkeeper, [goalkeeper_intention/3]).
:- use_module(representation, [intention_achieved/2]).
:- use_module(perceptions, [robot_name/2, robot_id/2, robot_x/2, robot_y/2,
                            robot_theta/2, robot_vx/2, robot_vy/2]).

/** <module> The decision: what each robot of a team does this frame

The pure half of the team's controller cycle (the paper's agent cycle
between get_perceptions and execute_action): from one frame's world and
beliefs (perceptions.pl) and the planners' answers, each robot's
intention and wheel speeds. No socket, no thread, no clock: team.pl
does the talking to the simulator and to the planner threads and calls
these predicates in order; a test calls them on canned worlds.

The state a team carries from frame to frame is one `decision` record
(library(record)):

    * players: Name-Role, every robot's base role (simple:role/3);
    * deliberating: `true` when the field players have planners;
    * fallback: the strategy that plays a robot with nothing planned:
      `simple` (simple.pl's simple_action/4, an intention per robot;
      the record's default) or `rakiduam` (Rakiduam 2007's rules,
      reactive.pl, which give wheels for the whole team at once: the
      team's default);
    * rakiduam: Rakiduam's memory (reactive.pl's state), `none` when
      the fallback is simple;
    * chaser, desires: goalgen's chaser and steady desires
      (Name-Goal) of the last frame;
    * intentions: Name-intent(Action, Since), the planner action each
      robot is executing and the sim time it was taken;
    * posted: Name-(Beliefs-Goal), what each planner was told last;
    * settled: planners whose plan is complete (answered noop);
    * replanning: planners whose repair failed and that have not
      answered since.

A team's frame, as team.pl runs it (0 and 5 for every team, the rest
when it deliberates):

    0. decision_frame/3: Rakiduam's rules take in the raw frame (they
       read it in their own units, and remember the last frames);
    1. decision_posts/6: goalgen's desires (with steady_desires/4's
       hysteresis), and the planners to post this frame with their
       perception: a planner is not posted when nothing has happened
       for it to plan about (unchanged_for/5);
    2. decision_wheels/7 for the robots whose planner was not posted
       (their wheels are sent while the posted planners think);
    3. decision_answers/4 on the planners' answers: settled and
       replanning, and the actions;
    4. decision_wheels/7 for the other robots, with those actions;
    5. decision_sent/3 with the wheels sent: Rakiduam's memory of its
       robots' commands is what they were really sent.

Each robot's intention comes, in order, from: a fresh planner action
(`action`); the intention being executed, while its effects do not
hold, its time-out has not passed and (for a dribble) the ball is still
at the robot's front (`intention`); the goal's cell held once reached
(`hold`, a block of that cell); the fallback strategy (`fallback` for a
deliberating field player, `reactive` for every robot of a team that
does not deliberate). A deliberating team's goalkeeper plays
goalkeeper.pl's rules (`keeper`). Each command names the source, so the
statistics can say how much of the play the plans drove. A deliberating
team's field players' wheels, whatever their source, pass
area_guarded_wheels/4: no wheels take one into the own goal area or
make it the fourth robot in the own penalty area (FIRA's penalty kicks).
*/

:- record decision(players:list=[], deliberating:boolean=false,
                   fallback:oneof([rakiduam, simple])=simple,
                   rakiduam=none, chaser=none, desires:list=[],
                   intentions:list=[], posted:list=[], settled:list=[],
                   replanning:list=[]).

%!  make_decision(+Fields, -Decision) is det.
%
%   A decision record with the given Fields (players(Players),
%   deliberating(Bool), fallback(Strategy), rakiduam(State), ...: the
%   record's fields; a `rakiduam` fallback needs reactive.pl's state,
%   rakiduam_init/2) and
%   the defaults for the rest: what a team knows before its first frame.
%
%   @error type_error(list, Fields); the record's errors for a field of
%   the wrong type.

%!  decision_players(+Decision, -Players) is det.
%!  decision_deliberating(+Decision, -Bool) is det.
%
%   The robots' base roles (Name-Role) and whether the field players
%   have planners.

%!  decision_posts(+World, +Beliefs, +Planners, +Decision0, -Decision,
%!                 -Posts) is det.
%
%   Step 1 of a frame: Posts is Name-percept(Own, Goal) for each planner
%   of Planners (robot names, in the planners' order) to be posted this
%   frame: Own the beliefs that bear on its goal (its own cell; for a
%   goal on the ball also the ball, whether it carries it, and for a
%   shot the opponents), Goal its desire (`none` without one). Decision
%   gets this frame's chaser and desires, and remembers the posts.
%
%   @error type_error(dict, World), type_error(list, Beliefs),
%   type_error(list, Planners).

decision_posts(World, Beliefs, Planners, Dec0, Dec, Posts) :-
    must_be(dict, World),
    must_be(list, Beliefs),
    must_be(list, Planners),
    decision_players(Dec0, Players),
    decision_chaser(Dec0, Chaser0),
    decision_desires(Dec0, Desires0),
    team_desires(Beliefs, Players, Chaser0, Desires1, Chaser),
    steady_desires(Desires0, Chaser, Desires1, Desires2),
    area_limited_desires(Beliefs, Chaser, Desires2, Desires),
    decision_intentions(Dec0, Intentions),
    findall(Name,
            ( member(Name-intent(A, Since), Intentions),
              live_intention(A, Since, World, Beliefs)
            ),
            Busy),
    decision_settled(Dec0, Settled),
    decision_replanning(Dec0, Replanning),
    decision_posted(Dec0, Last0),
    foldl(post_one(Beliefs, Desires, Busy, marks(Settled, Replanning)),
          Planners, Last0-[], Last-Posts0),
    reverse(Posts0, Posts),
    set_decision_fields([chaser(Chaser), desires(Desires), posted(Last)],
                        Dec0, Dec).

post_one(Beliefs, Desires, Busy, Marks, Name, Last0-Posts0, Last-Posts) :-
    (   memberchk(Name-Goal, Desires)
    ->  true
    ;   Goal = none
    ),
    robot_beliefs(Name, Goal, Beliefs, Own),
    (   memberchk(Name-Percept, Last0),
        unchanged_for(Name, Busy, Marks, Percept, Own-Goal)
    ->  Last = Last0,
        Posts = Posts0
    ;   (   selectchk(Name-_, Last0, Last1)
        ->  true
        ;   Last1 = Last0
        ),
        Last = [Name-(Own-Goal)|Last1],
        Posts = [Name-percept(Own, Goal)|Posts0]
    ).

%!  unchanged_for(+Name, +Busy, +Marks, +Posted, +Now) is semidet.
%
%   Now (Beliefs-Goal) tells Name's planner nothing its last perception
%   Posted did not: the same goal, and the same beliefs while Name is
%   busy or settled, or beliefs that differ from Posted only by Name's
%   progress while it is busy (under_way/3). A move, grab or dribble
%   under way changes the robot's cell (and a dribble the ball's) every
%   few frames; that is the intention being executed, not news, and the
%   intention's own end (achieved, timed out, ball lost) ends Busy.
%   Marks is marks(Settled, Replanning): a planner whose repair has just
%   failed (answer `replan`) holds a fresh plan it has not searched yet,
%   so it is always posted.

unchanged_for(Name, Busy, marks(Settled, Replanning), Own0-Goal0, Own-Goal) :-
    Goal0 == Goal,
    \+ memberchk(Name, Replanning),
    (   Own0 == Own
    ->  (   memberchk(Name, Busy)
        ->  true
        ;   memberchk(Name, Settled)
        )
    ;   memberchk(Name, Busy),
        under_way(Name, Own0, Own)
    ).

%   The beliefs Own0 and Own agree but for where Name is and, when Name
%   carries the ball in both, where the ball is.
under_way(Name, Own0, Own) :-
    exclude(progress_belief(Name, Own0), Own0, Rest0),
    exclude(progress_belief(Name, Own), Own, Rest),
    Rest0 == Rest.

progress_belief(Name, _, waiting_at(Name, _)).
progress_belief(Name, Own, waiting_at(ball, _)) :-
    memberchk(carrying(Name, ball), Own).

robot_beliefs(Name, Goal, Beliefs, Own) :-
    (   Goal = waiting_at(_, _)
    ->  include(own_belief(Name, position), Beliefs, Own)
    ;   Goal = carrying(_, _)
    ->  include(own_belief(Name, ball), Beliefs, Own)
    ;   include(own_belief(Name, shot), Beliefs, Own)
    ).

own_belief(Name, _, waiting_at(Name, _)).
own_belief(_, Kind, waiting_at(ball, _)) :-
    Kind \== position.
own_belief(Name, Kind, carrying(Name, ball)) :-
    Kind \== position.
own_belief(_, shot, waiting_at(opp(_), _)).

%!  decision_repost(+Name, +Decision0, -Decision) is det.
%
%   Forget what Name's planner was told, so decision_posts/6 posts it
%   the next frame even if its perception is unchanged (a goal was
%   added to it).

decision_repost(Name, Dec0, Dec) :-
    decision_posted(Dec0, Posted0),
    (   selectchk(Name-_, Posted0, Posted)
    ->  set_posted_of_decision(Posted, Dec0, Dec)
    ;   Dec = Dec0
    ).

%!  decision_answers(+Answers, +Decision0, -Decision, -Actions) is det.
%
%   Step 3 of a frame: Answers are the planners' answers,
%   Name-answer(Action, Outcome) (agent.pl); Actions is Name-Action. A
%   planner that answered noop with its plan complete (`planned`) is
%   settled: it has nothing to do until its perception changes. One
%   that answered `replan` is replanning until it answers again.
%
%   @error type_error(list, Answers).

decision_answers(Answers, Dec0, Dec, Actions) :-
    must_be(list, Answers),
    decision_settled(Dec0, Settled0),
    decision_replanning(Dec0, Replanning0),
    foldl(note_settled, Answers, Settled0-Actions, Settled-[]),
    findall(Name, member(Name-answer(_, replan), Answers), Failed),
    foldl(note_replanning(Answers), Replanning0, Failed, Replanning),
    set_decision_fields([settled(Settled), replanning(Replanning)],
                        Dec0, Dec).

%   Still replanning: a planner that has not answered since its `replan`.
note_replanning(Answers, Name, R0, R) :-
    (   memberchk(Name-_, Answers)
    ->  R = R0
    ;   R = [Name|R0]
    ).

note_settled(Name-answer(A, O), Settled0-[Name-A|As], Settled-As) :-
    (   selectchk(Name, Settled0, Settled1)
    ->  true
    ;   Settled1 = Settled0
    ),
    (   A == noop,
        O == planned
    ->  Settled = [Name|Settled1]
    ;   Settled = Settled1
    ).

%!  decision_wheels(+World, +Beliefs, +Actions, +Robots, +Decision0,
%!                  -Decision, -Commands) is det.
%
%   Steps 2 and 4 of a frame: Commands is command(Id, Name, Source,
%   Kind, wheels(Left, Right)) for each robot record of Robots
%   (team-mates of World), in their order: its intention (see the module
%   header for where it comes from and for Source; Kind is the
%   intention's name: move, grab, carry, kick, block, shoot, ...)
%   executed by actions.pl. Actions
%   (Name-Action) are the planners' fresh answers, [] when none are
%   taken for these robots. Decision gets the robots' intentions.
%
%   @error type_error(dict, World), type_error(list, Actions),
%   type_error(list, Robots).

decision_wheels(World, Beliefs, Actions, Robots, Dec0, Dec, Commands) :-
    must_be(dict, World),
    must_be(list, Actions),
    must_be(list, Robots),
    decision_desires(Dec0, Desires),
    foldl(robot_command(World, Beliefs, Desires, Actions), Robots,
          Commands, Dec0, Dec).

robot_command(World, Beliefs, Desires, Actions, Robot,
              command(Id, Name, Source, Kind, Wheels), Dec0, Dec) :-
    robot_name(Robot, Name),
    robot_id(Robot, Id),
    intention(World, Beliefs, Desires, Actions, Name, Dec0, I, Source, Dec),
    functor(I, Kind, _),
    intention_wheels(I, World, Dec0, Id, Wheels0),
    team_wheels(Dec0, World, Robot, Wheels0, Wheels).

%   A deliberating team's wheels keep out of the fouls of the goal-area
%   rules; a team that does not deliberate plays its strategy as it is.
team_wheels(Dec, World, Robot, Wheels0, Wheels) :-
    (   decision_deliberating(Dec, true)
    ->  area_guarded_wheels(World, Robot, Wheels0, Wheels)
    ;   Wheels = Wheels0
    ).

%   Rakiduam's wheels were given for the whole team by decision_frame/3
%   (none for a robot the frame did not have); any other intention is
%   executed by actions.pl.
intention_wheels(I, World, Dec, Id, Wheels) :-
    (   I = rakiduam(_)
    ->  decision_rakiduam(Dec, R),
        (   R \== none,
            rakiduam_wheels(R, Ws),
            member(W, Ws),
            get_dict(id, W, Id)
        ->  Wheels = wheels(W.left, W.right)
        ;   Wheels = wheels(0.0, 0.0)
        )
    ;   execute_action(I, World, Wheels)
    ).

%   Where an intention comes from, in order: a fresh planner action; the
%   intention being executed, while its effects do not yet hold and it
%   has not timed out; the goal's cell held once reached; the fallback
%   strategy.
intention(World, Beliefs, Desires, Actions, Name, Dec0, I, Source, Dec) :-
    player_role(Dec0, Name, Role),
    decision_intentions(Dec0, Intentions),
    (   Role \== goalkeeper,
        memberchk(Name-A, Actions),
        A \== noop
    ->  I = A,
        Source = action,
        set_intention(Name, A, World.t, Dec0, Dec)
    ;   Role \== goalkeeper,
        memberchk(Name-intent(A, Since), Intentions),
        live_intention(A, Since, World, Beliefs)
    ->  I = A,
        Source = intention,
        Dec = Dec0
    ;   Role \== goalkeeper,
        memberchk(Name-waiting_at(Name, Cell), Desires),
        memberchk(waiting_at(Name, Cell), Beliefs)
    ->  I = block(Name, Cell),
        Source = hold,
        drop_intention(Name, Dec0, Dec)
    ;   Role == goalkeeper,
        decision_deliberating(Dec0, true)
    ->  goalkeeper_intention(World, Name, I),
        Source = keeper,
        Dec = Dec0
    ;   fallback_intention(World, Dec0, Name, Role, I),
        drop_intention(Name, Dec0, Dec),
        (   decision_deliberating(Dec0, true)
        ->  Source = fallback
        ;   Source = reactive
        )
    ).

%   A robot the players do not list (a frame with more robots than the
%   field said) plays as the first defender.
player_role(Dec, Name, Role) :-
    decision_players(Dec, Players),
    (   memberchk(Name-Role0, Players)
    ->  Role = Role0
    ;   Role = defender(0)
    ).

fallback_intention(World, Dec, Name, Role, I) :-
    (   decision_fallback(Dec, rakiduam)
    ->  I = rakiduam(Name)
    ;   simple_action(World, Name, Role, I)
    ).

set_intention(Name, A, T, Dec0, Dec) :-
    drop_intention(Name, Dec0, Dec1),
    decision_intentions(Dec1, Is),
    set_intentions_of_decision([Name-intent(A, T)|Is], Dec1, Dec).

drop_intention(Name, Dec0, Dec) :-
    decision_intentions(Dec0, Is0),
    (   selectchk(Name-_, Is0, Is)
    ->  set_intentions_of_decision(Is, Dec0, Dec)
    ;   Dec = Dec0
    ).

live_intention(A, Since, World, Beliefs) :-
    intention_timeout(A, Max),
    World.t - Since =< Max,
    \+ intention_achieved(A, Beliefs),
    \+ lost_ball(A, Beliefs).

%   A dribble or a kick ends when the ball has left the robot.
lost_ball(carry(Ag, _, _), Beliefs) :-
    \+ memberchk(carrying(Ag, ball), Beliefs).

%!  intention_timeout(?Action, -Seconds) is nondet.
%
%   How long (sim seconds) a robot keeps executing a planner's Action
%   whose effects do not come about. Each is a few times what the
%   action takes when it goes well, so a slow success is not cut
%   short, while a robot blocked by an opponent or that lost the ball
%   gets a new plan within a second or two:
%
%     - move (one cell, 8 cm: a tenth of a second at the wheels'
%       limit): 1.5 s, for the half turn on the spot a robot facing away
%       from the cell first makes and a detour round a robot in the way;
%     - grab (getting behind the ball and onto it, from a neighbouring
%       cell): 2.0 s, for going round the ball (actions.pl's
%       go_around/4) as well;
%     - carry (dribbling the ball one cell): 2.5 s, as a grab plus the
%       push, which goes at the speed the ball keeps at the robot's face;
%     - kick (the push through a ball at the robot's face): 0.6 s: the
%       ball is off the robot within a few frames, or the kick failed.

intention_timeout(move(_, _, _), 1.5).
intention_timeout(grab(_, _, _), 2.0).
intention_timeout(carry(_, _, _), 2.5).
intention_timeout(kick(_, _, _), 0.6).

%!  fallback_wheels(+World, +Decision, -Commands) is det.
%
%   Commands (as decision_wheels/7, Source `reactive`) for every
%   team-mate of World on the fallback strategy alone: what the team
%   plays for a frame whose decision went wrong.
%
%   @error type_error(dict, World).

fallback_wheels(World, Dec, Commands) :-
    must_be(dict, World),
    findall(command(Id, Name, reactive, Kind, Wheels),
            ( member(Robot, World.mates),
              robot_name(Robot, Name),
              robot_id(Robot, Id),
              player_role(Dec, Name, Role),
              fallback_intention(World, Dec, Name, Role, I),
              functor(I, Kind, _),
              intention_wheels(I, World, Dec, Id, Wheels0),
              team_wheels(Dec, World, Robot, Wheels0, Wheels)
            ),
            Commands).

%!  area_guarded_wheels(+World, +Robot, +Wheels0, -Wheels) is det.
%
%   Wheels0 for Robot (a team-mate of World), unless they would commit
%   a foul of FIRA's goal-area rules (docs/protocol.md): a penalty kick
%   when the team has more than one robot in its own goal area or more
%   than three in its own penalty area, a robot being in an area when
%   its centre is. The goalkeeper (robot 0) always counts as the one in
%   the goal area and as one of the three in the penalty area, and
%   keeps its wheels. For a field player, area by area (the goal area
%   first):
%
%     - inside the area, with the keeper and the other field players
%       inside already at the limit: it drives out, up field past the
%       area's front;
%     - outside it, but its centre or the point the mean of its
%       velocity and its wheels' speed takes it to in
%       area_lookahead_s/1 within
%       area_margin_m/1 of the area, with the keeper and the other
%       field players that are there (inside, or within the margin now
%       or by their velocity) at the limit: beside the area it drives
%       out up field the same way, in front of it it backs off a step up
%       field (held just outside).
%
%   Robots about to enter count for each other, so two arriving in the
%   same frame are both held; a robot inside keeps its place against
%   those arriving.

area_guarded_wheels(World, Robot, Wheels0, Wheels) :-
    (   robot_id(Robot, Id),
        Id =\= 0,
        area_rule(DepthKey, WidthKey, Max),
        own_area_box(DepthKey, WidthKey, Box),
        area_exit(World, Robot, Wheels0, Box, Max, Exit)
    ->  area_exit_slow_radius_m(SR),
        drive_to(World, Robot, Exit, [avoid(false), slow_radius(SR)], Wheels)
    ;   Wheels = Wheels0
    ).

%   The goal-area rules the referee judges: the area (its depth and
%   width keys in the field geometry) and the most robots a team may
%   have in its own.
area_rule(goal_area_depth_m, goal_area_width_m, 1).
area_rule(penalty_area_depth_m, penalty_area_width_m, 3).

%   How far (m) outside an area a robot counts as arriving, and is held
%   or led out to: about half a robot, the distance the robots' traction
%   stops one from a cruising speed within a few frames.
area_margin_m(0.04).

%   How far ahead (s) a robot's velocity and wheels are followed to see
%   whether it enters an area: 15 frames, at the wheels' limit 30 cm.
%   With 0.1 s a robot arriving at half speed and braking still rolled
%   6 cm into the goal area (seed 105, frame log).
area_lookahead_s(0.25).

%   How far up field (m) past the widened area's front a robot is sent,
%   or past its own place when it is in front of the area: its wheels
%   reverse at once against the way it was going.
area_exit_step_m(0.05).

%   drive_to/5's slow radius (m) on the way out: the robot leaves at
%   full speed; with drive_to/5's default (0.15 m) it left at a fifth of
%   it and the speed it came in with carried it in (seed 103).
area_exit_slow_radius_m(0.02).

area_exit(World, Robot, wheels(L, R), Box, Max, Exit) :-
    robot_x(Robot, X),
    robot_y(Robot, Y),
    area_margin_m(M),
    (   in_own_box(Box, 0.0, X, Y)
    ->  robot_name(Robot, Name),
        aggregate_all(count,
                      ( other_field_player(World, Name, O),
                        robot_x(O, OX), robot_y(O, OY),
                        in_own_box(Box, 0.0, OX, OY)
                      ),
                      Others)
    ;   robot_theta(Robot, Th),
        area_lookahead_s(H),
        V is (L + R)/2,
        robot_vx(Robot, VX),
        robot_vy(Robot, VY),
        PX is X + H*(VX + V*cos(Th))/2,
        PY is Y + H*(VY + V*sin(Th))/2,
        (   in_own_box(Box, M, X, Y)
        ->  true
        ;   in_own_box(Box, M, PX, PY)
        ),
        robot_name(Robot, Name),
        aggregate_all(count,
                      ( other_field_player(World, Name, O),
                        arriving(Box, M, O)
                      ),
                      Others)
    ),
    Others + 2 > Max,
    exit_point(Box, M, X, Y, Exit).

other_field_player(World, Name, Robot) :-
    member(Robot, World.mates),
    robot_id(Robot, Id),
    Id =\= 0,
    robot_name(Robot, Other),
    Other \== Name.

%   Robot is in the area, within Margin of it, or heading there.
arriving(Box, Margin, Robot) :-
    robot_x(Robot, X),
    robot_y(Robot, Y),
    (   in_own_box(Box, Margin, X, Y)
    ->  true
    ;   area_lookahead_s(H),
        robot_vx(Robot, VX),
        robot_vy(Robot, VY),
        PX is X + H*VX,
        PY is Y + H*VY,
        in_own_box(Box, Margin, PX, PY)
    ).

%   Where a robot at (X, Y) leaves the area widened by Margin:
%   straight up field, area_exit_step_m/1 past the area's front when it
%   stands no further up field than that (inside the area or beside
%   it, at the end wall, where the opponents push it along the wall
%   into the area: stepping away from the wall gets it out of their
%   way), that far up field from its place when it is in front of the
%   area.
exit_point(box(Front, _), Margin, X, Y, point(EX, Y)) :-
    area_exit_step_m(Step),
    EX is max(X, Front + Margin) + Step.

%!  decision_frame(+Frame:dict, +Decision0, -Decision) is det.
%
%   Step 0 of a frame: with the `rakiduam` fallback, Rakiduam's rules
%   (reactive.pl) take in Frame, the frame message as received, and
%   give every robot its wheels for it (the fallback's, for the robots
%   that fall back).
%
%   @error bad_frame(Reason) for a frame without the ball or robots.

decision_frame(Frame, Dec0, Dec) :-
    decision_rakiduam(Dec0, R0),
    (   R0 == none
    ->  Dec = Dec0
    ;   rakiduam_step(Frame, R0, _, R),
        set_rakiduam_of_decision(R, Dec0, Dec)
    ).

%!  decision_sent(+Wheels:list, +Decision0, -Decision) is det.
%
%   Step 5: Wheels (_{id, left, right}) were sent for the frame;
%   Rakiduam's memory takes them as its robots' last commands.

decision_sent(Wheels, Dec0, Dec) :-
    decision_rakiduam(Dec0, R0),
    (   R0 == none
    ->  Dec = Dec0
    ;   rakiduam_commanded(Wheels, R0, R),
        set_rakiduam_of_decision(R, Dec0, Dec)
    ).
