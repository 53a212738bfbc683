:- module(field_grid,
          [ field_grid_configure/1,     % +FieldDict
            field_geometry/2,           % +Key, -Value
            grid_size/2,                % -Cols, -Rows
            cell_size/2,                % -WidthM, -HeightM
            point_to_cell_position/3,   % ?X, ?Y, ?Cell
            cell_center/3,              % +Cell, -X, -Y
            neighbor/2,                 % ?Cell, ?Cell1
            cell_distance/3,            % +Cell0, +Cell1, -Moves
            point_distance/5,           % +X0, +Y0, +X1, +Y1, -Metres
            cell_in_own_field/1,        % ?Cell
            centro_arco_propio/2,       % -Cell, -Point
            centro_arco_contrario/2,    % -Cell, -Point
            in_own_penalty_area/2,      % +X, +Y
            own_area_box/3,             % +DepthKey, +WidthKey, -Box
            in_own_box/4,               % +Box, +Margin, +X, +Y
            cell_in_own_goal_area/1,    % +Cell
            cell_in_own_penalty_area/1, % +Cell
            clamp_to_field/4            % +X0, +Y0, -X, -Y
          ]).
:- use_module(library(clpfd)).
:- set_prolog_flag(optimise, true).  % compiled arithmetic: every frame counts
:- use_module(library(error), [must_be/2, domain_error/2, existence_error/2]).
:- use_module(library(apply), [maplist/2]).

/** <module> The soccer field as a grid of cells

The planner reasons about the field as a grid of cells about the size of
a robot, as the original Rakiduam team did (28 columns by 23 rows over the
2.20 x 1.80 m middle-league field). The grid is derived from the field
geometry the simulator sends (docs/protocol.md), keeping the original's
cell size, so the small league (1.50 x 1.30 m) gets a 19 x 17 grid.

Everything here is *team-relative*: perceptions.pl turns every frame into
the team's own frame, in which the team defends the goal at -x and attacks
the goal at +x. The same code therefore plays blue and yellow. A cell is
cell(Col, Row), Col 1..Cols from the own goal line towards the opponent
goal, Row 1..Rows from -y to +y.

point_to_cell_position/3 is a relation over library(clpfd) integers: a
point gives its cell, a cell gives its centre point, and a cell whose
column and row are still unbound is constrained to the grid, with its
centre computed as soon as they are bound, so the planner can reason
about cells it has not chosen yet.

The geometry is process-wide (one simulator, one league); the default is
the middle league until field_grid_configure/1 is called.
*/

%   The original's cell: 2.20 m / 28 columns by 1.80 m / 23 rows.
original_cell(2.2/28, 1.8/23).

:- dynamic grid_value/2, grid_dims/6.

%   grid_value(Key, Value): one fact per key of the configured geometry,
%   so that a lookup (hundreds a frame) copies one number out of the
%   database, not the whole geometry dict. grid_dims(Length, Width,
%   Cols, Rows, CellW, CellH): the grid in one fact, for the conversions
%   between points and cells that every object needs every frame.

%!  field_grid_configure(+Field:dict) is det.
%
%   Derive the grid from the geometry of a `field` message of the wire
%   protocol (a dict with at least `length_m` and `width_m`; the other
%   keys of docs/protocol.md are kept for field_geometry/2).
%
%   @error type_error(dict, Field) when Field is not a dict.
%   @error existence_error(key, K) when length_m or width_m is missing.
%   @error domain_error(positive_field_size, L-W) for a degenerate field.

field_grid_configure(Field) :-
    must_be(dict, Field),
    forall(member(K, [length_m, width_m]),
           (   get_dict(K, Field, _)
           ->  true
           ;   existence_error(key, K)
           )),
    L is float(Field.length_m),
    W is float(Field.width_m),
    (   L > 0.1, W > 0.1
    ->  true
    ;   domain_error(positive_field_size, L-W)
    ),
    original_cell(CW0, CH0),
    Cols is max(2, round(L/CW0)),
    Rows is max(2, round(W/CH0)),
    CW is L/Cols,
    CH is W/Rows,
    put_dict(_{cols:Cols, rows:Rows, cell_w:CW, cell_h:CH,
               length:L, width:W}, Field, Grid),
    dict_pairs(Grid, _, Pairs),
    with_mutex(field_grid,
               (   retractall(grid_value(_, _)),
                   retractall(grid_dims(_, _, _, _, _, _)),
                   forall(member(K-V, Pairs), assertz(grid_value(K, V))),
                   assertz(grid_dims(L, W, Cols, Rows, CW, CH))
               )).

%!  field_geometry(+Key, -Value) is det.
%
%   Value of Key in the configured field: the protocol's keys (e.g.
%   `goal_width_m`, docs/protocol.md) plus `cols`, `rows`, `cell_w`,
%   `cell_h`, `length`, `width`. A protocol key the simulator did not
%   send has the middle league's value (default_value/2), so every
%   module takes the field's numbers from here and types none.
%
%   @error type_error(atom, Key) when Key is not an atom.
%   @error existence_error(field_geometry, Key) for a key neither
%   configured nor known.

field_geometry(Key, Value) :-
    (   grid_value(Key, V)
    ->  Value = V
    ;   must_be(atom, Key),
        default_value(Key, V)
    ->  Value = V
    ;   existence_error(field_geometry, Key)
    ).

%   The middle league (FIRA Middle League SimuroSot, the simulator's
%   default: sim/soccersim's league table, docs/protocol.md), used
%   before the simulator sends its field and for keys it leaves out.
default_value(length_m, 2.2).
default_value(width_m, 1.8).
default_value(goal_width_m, 0.4).
default_value(goal_depth_m, 0.15).
default_value(goal_area_depth_m, 0.15).
default_value(goal_area_width_m, 0.5).
default_value(center_circle_radius_m, 0.25).
default_value(corner_m, 0.07).
default_value(penalty_area_depth_m, 0.35).
default_value(penalty_area_width_m, 0.8).
default_value(robot_size_m, 0.075).
default_value(ball_radius_m, 0.02135).
default_value(max_wheel_speed_mps, 1.2).
default_value(wheel_track_m, 0.065).
default_value(robots_per_team, 5).
default_value(dt_s, 0.016666666666666666).

%!  grid_size(-Cols:int, -Rows:int) is det.

grid_size(Cols, Rows) :-
    grid_dims(_, _, Cols, Rows, _, _).

%!  cell_size(-WidthM:float, -HeightM:float) is det.

cell_size(CW, CH) :-
    grid_dims(_, _, _, _, CW, CH).

%!  point_to_cell_position(?X, ?Y, ?Cell) is det.
%
%   Cell = cell(Col, Row) is the grid cell holding the point (X, Y)
%   (team frame, metres). With X and Y numbers, the cell follows (a
%   point outside the field maps to the nearest border cell). Otherwise
%   Col and Row are constrained to the grid with clpfd and X, Y become
%   the cell's centre as soon as Col and Row are bound.
%
%   @error type_error(cell, Cell) when Cell is not a cell(_, _) term.

point_to_cell_position(X, Y, Cell) :-
    (   var(Cell)
    ->  Cell = cell(C, R)
    ;   Cell = cell(C, R)
    ->  true
    ;   must_be(cell, Cell)
    ),
    (   number(X), number(Y)
    ->  point_cell(X, Y, C0, R0),       % a constrained C, R checks these
        C = C0,
        R = R0
    ;   grid_size(Cols, Rows),
        C in 1..Cols,
        R in 1..Rows,
        when(ground(C-R), cell_center(cell(C, R), X, Y))
    ).

:- multifile error:has_type/2.
error:has_type(cell, cell(C, R)) :-
    (   var(C) ; integer(C) ),
    (   var(R) ; integer(R) ),
    !.

point_cell(X, Y, C, R) :-
    grid_dims(L, W, Cols, Rows, CW, CH),
    C is max(1, min(Cols, floor((X + L/2)/CW) + 1)),
    R is max(1, min(Rows, floor((Y + W/2)/CH) + 1)).

%!  cell_center(+Cell, -X:float, -Y:float) is det.
%
%   The centre of Cell in the team frame.
%
%   @error domain_error(grid_cell, Cell) when Cell is outside the grid.

cell_center(cell(C, R), X, Y) :-
    grid_dims(L, W, Cols, Rows, CW, CH),
    (   integer(C), integer(R), between(1, Cols, C), between(1, Rows, R)
    ->  true
    ;   domain_error(grid_cell, cell(C, R))
    ),
    X is (C - 0.5)*CW - L/2,
    Y is (R - 0.5)*CH - W/2.

%!  neighbor(?Cell, ?Cell1) is nondet.
%
%   Cell1 is one of the (up to) eight cells around Cell inside the grid:
%   one `move` of the planner. Enumerates Cell1 when Cell is bound, and
%   every pair when neither is.

neighbor(cell(C, R), cell(C1, R1)) :-
    grid_size(Cols, Rows),
    (   integer(C), integer(R)
    ->  true
    ;   integer(C1), integer(R1)
    ->  true
    ;   between(1, Cols, C),
        between(1, Rows, R)
    ),
    (   integer(C)
    ->  member(DC-DR, [1-0, 1-1, 0-1, -1-1, -1-0, -1 - -1, 0 - -1, 1 - -1]),
        C1 is C + DC,
        R1 is R + DR,
        between(1, Cols, C1),
        between(1, Rows, R1)
    ;   neighbor(cell(C1, R1), cell(C, R))
    ).

%!  cell_distance(+Cell0, +Cell1, -Moves:int) is det.
%
%   The number of moves between two cells (king moves: Chebyshev).
%
%   @error type_error(cell, Cell) for a Cell that is not a cell(_, _).

cell_distance(Cell0, Cell1, D) :-
    must_be(cell, Cell0),
    must_be(cell, Cell1),
    Cell0 = cell(C0, R0),
    Cell1 = cell(C1, R1),
    D is max(abs(C1 - C0), abs(R1 - R0)).

%!  point_distance(+X0, +Y0, +X1, +Y1, -Metres:float) is det.
%
%   @error type_error(number, V) for a coordinate that is not a number.

point_distance(X0, Y0, X1, Y1, D) :-
    maplist(must_be(number), [X0, Y0, X1, Y1]),
    D is sqrt((X1 - X0)**2 + (Y1 - Y0)**2).

%!  cell_in_own_field(?Cell) is semidet.
%
%   Cell lies in the team's own half (the half it defends). Enumerates
%   the own half's cells when Cell is unbound.

cell_in_own_field(cell(C, R)) :-
    grid_size(Cols, Rows),
    Half is Cols // 2,
    (   integer(C),
        integer(R)
    ->  % the goal generator asks this of known cells many times a
        % frame: no constraint to post and take down
        between(1, Half, C),
        between(1, Rows, R)
    ;   C in 1..Half,
        R in 1..Rows,
        (   ground(C-R)
        ->  true
        ;   label([C, R])
        )
    ).

%!  centro_arco_propio(-Cell, -Point) is det.
%
%   The own goal's centre: Point = point(X, Y) the middle of the own
%   goal line, Cell the grid cell in front of the goal mouth just
%   outside the goal area (where a defender waits, the paper's
%   Example 1; the goalkeeper has the goal area).

centro_arco_propio(cell(C, R), point(X, 0.0)) :-
    field_geometry(length, L),
    X is -L/2,
    field_geometry(goal_area_depth_m, GA),
    cell_size(CW, _),
    C is floor(GA/CW) + 2,
    middle_row(R).

%!  centro_arco_contrario(-Cell, -Point) is det.
%
%   The opponent goal's centre and the cell in front of it.

centro_arco_contrario(cell(Cols, R), point(X, 0.0)) :-
    field_geometry(length, L),
    grid_size(Cols, _),
    X is L/2,
    middle_row(R).

middle_row(R) :-
    grid_size(_, Rows),
    R is (Rows + 1) // 2.

%!  in_own_penalty_area(+X, +Y) is semidet.
%
%   The point lies in the own penalty area (team frame).
%
%   @error type_error(number, V) for a coordinate that is not a number.

in_own_penalty_area(X, Y) :-
    must_be(number, X),
    must_be(number, Y),
    own_area_box(penalty_area_depth_m, penalty_area_width_m, Box),
    in_own_box(Box, 0.0, X, Y).

%!  own_area_box(+DepthKey, +WidthKey, -Box) is det.
%
%   Box = box(Front, HalfWidth): the area in front of the own goal whose
%   depth and width are the geometry's DepthKey and WidthKey (the goal
%   area, the penalty area), as the points with X =< Front and |Y| =<
%   HalfWidth in the team frame (the goal box behind the line included,
%   as the referee judges).

own_area_box(DepthKey, WidthKey, box(Front, HalfWidth)) :-
    field_geometry(length, L),
    field_geometry(DepthKey, D),
    field_geometry(WidthKey, W),
    Front is -L/2 + D,
    HalfWidth is W/2.

%!  in_own_box(+Box, +Margin, +X, +Y) is semidet.
%
%   The point lies within Margin of own_area_box/3's Box.

in_own_box(box(Front, HalfWidth), Margin, X, Y) :-
    X =< Front + Margin,
    abs(Y) =< HalfWidth + Margin.

%!  cell_in_own_goal_area(+Cell) is semidet.
%
%   A robot standing at Cell's centre would be inside the own goal area
%   (some part of it: the area's depth and width widened by half a
%   robot), the goalkeeper's: FIRA gives a penalty kick against a
%   team with a second robot there.
%
%   @error type_error(cell, Cell).

cell_in_own_goal_area(Cell) :-
    field_geometry(robot_size_m, S),
    Margin is S/2,
    cell_in_own_box(Cell, goal_area_depth_m, goal_area_width_m, Margin).

%!  cell_in_own_penalty_area(+Cell) is semidet.
%
%   A robot making for Cell's centre may end up inside the own penalty
%   area: the centre lies within the area widened by a robot length (a
%   robot stands a few centimetres off its cell's centre, and crosses
%   the border on its way). FIRA gives a penalty kick against a team
%   with more than three robots there.
%
%   @error type_error(cell, Cell).

cell_in_own_penalty_area(Cell) :-
    field_geometry(robot_size_m, S),
    cell_in_own_box(Cell, penalty_area_depth_m, penalty_area_width_m, S).

%   Cell's centre lies within Margin of the own goal's box whose depth
%   and width are the geometry's DepthKey and WidthKey.
cell_in_own_box(Cell, DepthKey, WidthKey, Margin) :-
    must_be(cell, Cell),
    cell_center(Cell, X, Y),
    own_area_box(DepthKey, WidthKey, Box),
    in_own_box(Box, Margin, X, Y).

%!  clamp_to_field(+X0, +Y0, -X, -Y) is det.
%
%   The nearest point to (X0, Y0) at least half a robot inside the walls.
%
%   @error type_error(number, V) for a coordinate that is not a number.

clamp_to_field(X0, Y0, X, Y) :-
    must_be(number, X0),
    must_be(number, Y0),
    grid_dims(L, W, _, _, _, _),
    field_geometry(robot_size_m, S),
    MX is L/2 - S*0.6,
    MY is W/2 - S*0.6,
    X is max(-MX, min(MX, X0)),
    Y is max(-MY, min(MY, Y0)).

:- initialization(configure_default_field).

configure_default_field :-
    default_value(length_m, L),
    default_value(width_m, W),
    field_grid_configure(_{league:middle, length_m:L, width_m:W}).
