/*  bin/cpop plan|agent: the planner and the continuous planner on the
    command line.  Run as `swipl pl/cli.pl COMMAND ARGS...` (bin/cpop does).
*/

:- module(cli,
          [ main/0,
            cli_task/2,                 % +Options, -Task
            parse_perception/3,         % +Task, +Line, -Percepts
            parse_goals/3,              % +Task, +Text, -Goals
            format_action/3             % +Task, +Action, -Text
          ]).

:- prolog_load_context(directory, Dir),
   (   user:file_search_path(cpop, Dir)
   ->  true
   ;   asserta(user:file_search_path(cpop, Dir))
   ).

:- use_module(cpop(pop), [pop_search/5, initial_plan/2, plan_steps/2, condition_kind/3,
                           pddl_search_options/1]).
:- use_module(cpop(continuouspop),
              [ continuouspop_init/2, update_effects/1, add_goals/1,
                remove_flaw/4, empty_plan/1
              ]).
:- use_module(cpop(plan_display), [plan_dot/2]).
:- use_module(cpop(pddl), [pddl_load/5, pddl_state/4, pddl_goals/4, pddl_action_text/3,
                            pddl_plan_cost/4]).
:- use_module(cpop(command_line),
              [ command_table/1, command_options/4, usage_error/2,
                command_failed/2, message_text/2
              ]).
:- use_module(library(option), [option/3]).
:- use_module(library(readutil), [read_line_to_codes/2]).
:- use_module(library(utf8), [utf8_codes//1]).
:- use_module(library(lists), [member/2, append/2, reverse/2]).
:- use_module(library(apply), [maplist/2]).

/** <module> The command line: `bin/cpop plan` and `bin/cpop agent`

    bin/cpop plan --domain blocks --state '[...]' --goal '[...]' [OPTIONS]
    bin/cpop plan DOMAIN.pddl PROBLEM.pddl [OPTIONS]

prints the plan's steps, one per line, in an order that executes them
(for PDDL in the IPC format, `(action arg ...)`, and `; cost N, time T
s` on stderr).  Exit status 0 with a plan, 1 with none (the message says
whether the depth bound was exhausted or a time or node limit ran out),
2 for bad input (a message, no stack trace).

    bin/cpop agent --domain blocks --goal '[on(c,d),on(d,b)]' [OPTIONS]
    bin/cpop agent DOMAIN.pddl PROBLEM.pddl [OPTIONS]

is the continuous planner on a line protocol (docs/agent-protocol.md):
each line of stdin is a perception, the whole current state (a Prolog
list of ground atoms, or PDDL atoms), and gets exactly one line on
stdout, the action to take or `noop`, flushed at once.  `goal ...` adds
goals (reply `noop`).  A line that cannot be read gets `noop` and a
message on stderr; end of input ends the agent with status 0.

The options of each command are its table below (library(main)'s
opt_type/3 and opt_help/2 in the module `cpop_plan` or `cpop_agent`,
read by pl/command_line.pl); `bin/cpop plan --help` prints it.

On PDDL files (pl/pddl.pl) the plan is printed in the IPC format,
`(action arg ...)`, and the agent's lines are PDDL atoms
(docs/agent-protocol.md).  `plan` writes `; cost N, time T s` on stderr
and, with --output, the plan to FILE instead of stdout; a PDDL plan ends,
as IPC plans do, in `; cost = N (general cost)` when the problem's metric
is `minimize (total-cost)` (N the sum of the action costs), else in
`; cost = N (unit cost)`.

The search strategy of `plan` (pop.pl's options): `--weight W` (f = g +
W*h, W >= 1), `--heuristic` (`add`, or `addr`: an open condition an
existing step can supply costs nothing) and `--flaw-order` (`lcfr`, or
`zlifo`: a forced flaw first, else the newest).  With none of the three,
a Prolog domain is planned with a portfolio of strategies taking turns:
forward chaining, pop.pl's default (A* with h_add and LCFR), ZLIFO,
h_FF (task_portfolio/2 says why); and a PDDL task with
pop:pddl_search_options/1, a portfolio too (bench/results/search.md
says why).  Giving any of the three plans with that one strategy.

The command is built from four predicates that each domain source
(Prolog modules, PDDL files) answers with clauses of its own:

  - cli_task(+Options, -Task): the parsed command line to
    `task(Kind, Domain, State, Goals)`;
  - parse_perception(+Task, +Line, -Percepts),
    parse_goals(+Task, +Text, -Goals) and format_action(+Task, +Action,
    -Text): the agent's line format for the task's Kind (format_action/3
    also writes the steps of `plan`).

Options are the `Name(Value)` terms of the command's table, one per flag
given (`--time-limit 2` gives `time_limit(2)`, `--state` and `--goal`
their text as a string), plus `files(Paths)` for the arguments that are
not options.
*/

:- multifile
    cli_task/2,
    parse_perception/3,
    parse_goals/3,
    format_action/3.

:- initialization(main, main).

%!  main is det.
%
%   Run the command in the process's argv and halt with its status.

main :-
    current_prolog_flag(argv, Argv),
    (   Argv = [Cmd|Args],
        memberchk(Cmd, [plan, agent])
    ->  catch(command(Cmd, Args, Status), E,
              ( command_failed(Cmd, E),
                Status = 2
              ))
    ;   format(user_error, "cpop: the command is plan or agent~n", []),
        Status = 2
    ),
    halt(Status).

command(Cmd, Args, Status) :-
    (   catch(command_options(Cmd, Args, Files, Options0),
              error(opt_error(value_type(Flag, Type, Found)), _),
              value_error(Flag, Type, Found))
    ->  Options = [files(Files)|Options0],
        run_command(Cmd, Options, Status)
    ;   Status = 0
    ).

%   A value not of its flag's type, said as plan's and agent's other
%   usage errors are (and as scripts and tests of theirs read them):
%   `--flaw-order must be lcfr or zlifo: fifo`.  (Every number flag of
%   theirs is a non-negative quantity.)
value_error(Flag0, Type, Found) :-
    atomic_list_concat(Words, '_', Flag0),
    atomic_list_concat(Words, '-', Flag),
    phrase(type_text(Type), Codes),
    usage_error("--~w must be ~s: ~w", [Flag, Codes, Found]).

type_text(A|B) -->
    type_text(A),
    " or ",
    type_text(B).
type_text(oneof(Values)) -->
    { atomic_list_concat(Values, ' or ', Text),
      atom_codes(Text, Codes)
    },
    Codes.
type_text(number) -->
    "a non-negative number".
type_text(nonneg) -->
    "a non-negative integer".
type_text(Type) -->
    { format(codes(Codes), "of type ~w", [Type]) },
    Codes.

run_command(plan, Options, Status) :-
    plan_command(Options, Status).
run_command(agent, Options, Status) :-
    agent_command(Options, Status).

                 /*******************************
                 *           OPTIONS            *
                 *******************************/

:- command_table(plan).
:- command_table(agent).

%   bin/cpop plan

cpop_plan:opt_help(help(header),
                   "Find a partial-order plan and print its steps, one a line, in an order\n\c
                    that executes them.\n").
cpop_plan:opt_help(help(usage),
                   " --domain NAME --state LIST --goal LIST [options]\n\c
                    \x20      bin/cpop plan DOMAIN.pddl PROBLEM.pddl [options]").
cpop_plan:opt_help(help(footer),
                   [ nl, "Exit status 0 with a plan, 1 with none, 2 for bad input."-[], nl,
                     "With none of --weight, --heuristic and --flaw-order, a Prolog domain is \c
                      planned with"-[], nl,
                     "strategies taking turns (forward chaining, A* over h_add and LCFR, ZLIFO, \c
                      h_FF),"-[], nl,
                     "a PDDL task with pop.pl's PDDL portfolio (pddl_search_options/1)."-[], nl
                   ]).

cpop_plan:opt_type(domain, domain, atom).
cpop_plan:opt_meta(domain, 'NAME').
cpop_plan:opt_help(domain, "the Prolog domain: pl/domains/NAME.pl, or a .pl file").

cpop_plan:opt_type(state, state, string).
cpop_plan:opt_meta(state, 'LIST').
cpop_plan:opt_help(state, "the state, a Prolog list of ground atoms").

cpop_plan:opt_type(goal, goal, string).
cpop_plan:opt_meta(goal, 'LIST').
cpop_plan:opt_help(goal, "the goals, a Prolog list of ground atoms").

cpop_plan:opt_type(depth, depth, nonneg).
cpop_plan:opt_meta(depth, 'N').
cpop_plan:opt_help(depth, "the depth bound: plans of at most N steps (default 30 for \c
                            --domain; 1000 for PDDL, so that a PDDL plan is bounded by time, \c
                            not by length)").

cpop_plan:opt_type(time_limit, time_limit, number).
cpop_plan:opt_meta(time_limit, 'S').
cpop_plan:opt_help(time_limit, "give up after S seconds (default: no limit)").

cpop_plan:opt_type(max_nodes, max_nodes, nonneg).
cpop_plan:opt_meta(max_nodes, 'N').
cpop_plan:opt_help(max_nodes, "give up after N partial plans (default: no limit)").

cpop_plan:opt_type(output, output, file).
cpop_plan:opt_help(output, "write the plan to FILE, not stdout").

cpop_plan:opt_type(dot, dot, file).
cpop_plan:opt_help(dot, "write the partial-order plan as a Graphviz graph to FILE").

cpop_plan:opt_type(weight, weight, number).
cpop_plan:opt_meta(weight, 'W').
cpop_plan:opt_help(weight, "weighted A*: f = g + W*h, W >= 1").

cpop_plan:opt_type(heuristic, heuristic, oneof([add, addr])).
cpop_plan:opt_meta(heuristic, 'add|addr').
cpop_plan:opt_help(heuristic, "h_add, or addr: an open condition an existing step can supply \c
                               costs nothing").

cpop_plan:opt_type(flaw_order, flaw_order, oneof([lcfr, zlifo])).
cpop_plan:opt_meta(flaw_order, 'lcfr|zlifo').
cpop_plan:opt_help(flaw_order, "lcfr (least cost flaw repair), or zlifo: a forced flaw first, \c
                                else the newest").

%   bin/cpop agent

cpop_agent:opt_help(help(header),
                    "The continuous planner on stdin and stdout: one perception (the whole\n\c
                     state) a line in, one action (or noop) a line out; `goal LIST` adds\n\c
                     goals (docs/agent-protocol.md).\n").
cpop_agent:opt_help(help(usage),
                    " --domain NAME --goal LIST [options]\n\c
                     \x20      bin/cpop agent DOMAIN.pddl PROBLEM.pddl [options]").

cpop_agent:opt_type(domain, domain, atom).
cpop_agent:opt_meta(domain, 'NAME').
cpop_agent:opt_help(domain, "the Prolog domain: pl/domains/NAME.pl, or a .pl file").

cpop_agent:opt_type(goal, goal, string).
cpop_agent:opt_meta(goal, 'LIST').
cpop_agent:opt_help(goal, "the first goals, a Prolog list of ground atoms").

cpop_agent:opt_type(depth, depth, nonneg).
cpop_agent:opt_meta(depth, 'N').
cpop_agent:opt_help(depth, "the depth bound of a repair (default 12)").

cpop_agent:opt_type(cycle_time, cycle_time, number|oneof([none])).
cpop_agent:opt_type(time_limit, cycle_time, number|oneof([none])).
cpop_agent:opt_meta(cycle_time, 'S').
cpop_agent:opt_help(cycle_time, "the seconds a cycle searches at most, setting the search up \c
                                 included (default 0.1; none: no bound), the search resumed \c
                                 next cycle while the state and goals stay the same").

cpop_agent:opt_type(max_nodes, max_nodes, nonneg).
cpop_agent:opt_meta(max_nodes, 'N').
cpop_agent:opt_help(max_nodes, "the partial plans a cycle expands at most (default: no bound; \c
                                with --cycle-time none the replies do not depend on the \c
                                machine)").

%   A list of ground terms from the text of option Name.
list_option(Options, Name, List) :-
    Term =.. [Name, Text],
    (   memberchk(Term, Options)
    ->  text_list(Text, List, Name)
    ;   usage_error("missing --~w", [Name])
    ).

text_list(Text, List, What) :-
    catch(term_string(List, Text), error(syntax_error(Why), _),
          usage_error("cannot read --~w (syntax error: ~w): ~w", [What, Why, Text])),
    (   is_list(List),
        ground(List)
    ->  true
    ;   usage_error("--~w must be a list of ground atoms: ~w", [What, Text])
    ).

%   The value of a number option, at least Min, or Default.
number_option(Options, Name, Min, Default, Value) :-
    Term =.. [Name, Value0],
    (   memberchk(Term, Options)
    ->  (   (   Value0 == none
            ;   Value0 >= Min
            )
        ->  Value = Value0
        ;   atomic_list_concat(Words, '_', Name),
            atomic_list_concat(Words, '-', Flag),
            usage_error("--~w must be a number of at least ~w: ~w", [Flag, Min, Value0])
        )
    ;   Value = Default
    ).

                 /*******************************
                 *            TASKS             *
                 *******************************/

%!  cli_task(+Options, -Task) is semidet.
%
%   Task = task(prolog, Domain, State, Goals) for `--domain NAME`: the
%   module of pl/domains/NAME.pl, or of a Prolog file named by path.
%   State is [] when --state is absent (the agent's case).

cli_task(Options, task(prolog, Domain, State, Goals)) :-
    memberchk(domain(Name0), Options),
    atom_string(Name, Name0),
    \+ file_name_extension(_, pddl, Name),
    load_domain(Name, Domain),
    (   memberchk(state(_), Options)
    ->  list_option(Options, state, State)
    ;   State = []
    ),
    list_option(Options, goal, Goals),
    maplist(check_goal(Domain), Goals).

%   Task = task(pddl, Domain, State, Goals) for two PDDL files, the
%   domain and the problem: Domain the module pl/pddl.pl compiles them
%   into, State the problem's :init, Goals its :goal.

cli_task(Options, task(pddl, Domain, State, Goals)) :-
    \+ memberchk(domain(_), Options),
    memberchk(files([DomainFile, ProblemFile]), Options),
    forall(member(F, [DomainFile, ProblemFile]),
           (   access_file(F, read),
               exists_file(F)
           ->  true
           ;   usage_error("cannot read ~w", [F])
           )),
    pddl_load(DomainFile, ProblemFile, Domain, State, Goals).

check_goal(Domain, Goal) :-
    condition_kind(Domain, Goal, _).

load_domain(Name, Domain) :-
    (   sub_atom(Name, _, _, 0, '.pl')
    ->  File = Name
    ;   atom_concat('domains/', Name, Rel),
        absolute_file_name(cpop(Rel), File, [file_type(prolog), access(read), file_errors(fail)])
    ->  true
    ;   usage_error("unknown domain ~w (no pl/domains/~w.pl)", [Name, Name])
    ),
    (   exists_file(File)
    ->  true
    ;   usage_error("no domain file ~w", [File])
    ),
    absolute_file_name(File, Path),
    load_files(Path, [imports([])]),
    (   source_file_property(Path, module(Domain))
    ->  true
    ;   usage_error("~w is not a module file", [File])
    ).

task(Options, Task) :-
    (   cli_task(Options, Task0)
    ->  Task = Task0
    ;   usage_error("give --domain NAME, or the files DOMAIN.pddl PROBLEM.pddl", [])
    ).

%!  parse_perception(+Task, +Line, -Percepts) is semidet.
%
%   Percepts is the list of ground atoms written on Line (Prolog syntax).

parse_perception(task(prolog, _, _, _), Line, Percepts) :-
    catch(term_string(Percepts, Line), _, fail),
    is_list(Percepts),
    ground(Percepts),
    maplist(callable, Percepts).
parse_perception(task(pddl, Domain, _, _), Line, Percepts) :-
    input_line_number(N),
    (   Line == ""
    ->  usage_error("stdin:~d: an empty line is no state", [N])
    ;   pddl_state(Domain, Line, stdin:N, Percepts)
    ).

%!  parse_goals(+Task, +Text, -Goals) is det.
%
%   Goals is the list of goals written after `goal ` on an agent's line.
%
%   @error cpop_usage(Message) or a PDDL error when Text is not goals of
%   the task's domain.

parse_goals(task(prolog, Domain, _, _), Text, Goals) :-
    text_list(Text, Goals, goal),
    maplist(check_goal(Domain), Goals).
parse_goals(task(pddl, Domain, _, _), Text, Goals) :-
    input_line_number(N),
    pddl_goals(Domain, Text, stdin:N, Goals).

%   The number of the line of stdin in hand, for error positions: the
%   agent counts the lines it reads.  (line_count/2 of user_input also
%   counts what is written to the terminal or pipe.)
input_line_number(N) :-
    flag(cpop_agent_line, N, N).

%!  format_action(+Task, +Action, -Text) is det.
%
%   Text is how Action is written on the agent's stdout.

format_action(task(prolog, _, _, _), Action, Text) :-
    format(string(Text), "~q", [Action]).
format_action(task(pddl, Domain, _, _), Action, Text) :-
    (   Action == noop
    ->  Text = "noop"
    ;   pddl_action_text(Domain, Action, Text)
    ).

                 /*******************************
                 *           COMMANDS           *
                 *******************************/

plan_command(Options, Status) :-
    Task = task(_, Domain, State, Goals),
    task(Options, Task),
    plan_default_depth(Task, DefaultDepth),
    option(depth(Depth), Options, DefaultDepth),
    search_limits(Options, Limits),
    search_strategy(Options, Task, Strategy),
    append([[depth(Depth)], Limits, Strategy], SearchOptions),
    initial_plan(Goals, Plan0),
    pop_search(Domain, State, Plan0, Result, SearchOptions),
    (   Result = plan(Plan, stats(_, _, Seconds))
    ->  plan_steps(Plan, Steps),
        write_steps(Options, Task, Steps),
        plan_cost(Task, Steps, Cost, _),
        format(user_error, "; cost ~w, time ~2f s~n", [Cost, Seconds]),
        (   memberchk(dot(DotFile), Options)
        ->  plan_dot(Plan, Dot),
            setup_call_cleanup(open(DotFile, write, Out),
                               write(Out, Dot),
                               close(Out))
        ;   true
        ),
        Status = 0
    ;   Result = no_plan(Why, _),
        no_plan_message(Why, Depth, Limits, Message),
        format(user_error, "cpop: no plan: ~w~n", [Message]),
        Status = 1
    ).

% The steps, one a line, on stdout or in the --output file.
write_steps(Options, Task, Steps) :-
    (   memberchk(output(File), Options)
    ->  setup_call_cleanup(open(File, write, Out),
                           write_steps_to(Out, Task, Steps),
                           close(Out))
    ;   write_steps_to(current_output, Task, Steps)
    ).

write_steps_to(Out, Task, Steps) :-
    forall(member(S, Steps),
           ( format_action(Task, S, Text),
             format(Out, "~s~n", [Text])
           )),
    (   Task = task(pddl, _, _, _)
    ->  plan_cost(Task, Steps, Cost, Kind),
        format(Out, "; cost = ~w (~w cost)~n", [Cost, Kind])
    ;   true
    ).

% A PDDL plan's cost is its metric's (pl/pddl.pl); any other's its length.
plan_cost(task(pddl, Domain, _, _), Steps, Cost, Kind) :-
    !,
    pddl_plan_cost(Domain, Steps, Cost, Kind).
plan_cost(_, Steps, Cost, unit) :-
    length(Steps, Cost).

search_limits(Options, Limits) :-
    number_option(Options, time_limit, 0, none, T),
    option(max_nodes(N), Options, none),
    findall(L, ( T \== none, L = time_limit(T)
               ; N \== none, L = max_nodes(N)
               ),
            Limits).

%!  search_strategy(+Options, +Task, -SearchOptions) is det.
%
%   The pop_search/5 options for --weight, --heuristic and --flaw-order,
%   or, with none of them, the task's default, a portfolio
%   (task_portfolio/2).
%
%   @error cpop_usage(Message) for a weight below 1.

search_strategy(Options, Task, Strategy) :-
    number_option(Options, weight, 1, none, W),
    findall(S, ( W \== none, S = weight(W)
               ; member(Name, [heuristic, flaw_order]),
                 S =.. [Name, _],
                 memberchk(S, Options)
               ),
            Given),
    (   Given == []
    ->  task_search_options(Task, Strategy)
    ;   Strategy = Given
    ).

% The depth bound of `plan` without --depth: 30 steps for a Prolog
% domain, and for PDDL 1000, more than any plan of bench/ipc needs (the
% longest shortest plan of its default problems is gripper 05's 35
% steps), so that a PDDL plan is bounded by time, not by length.
plan_default_depth(task(Kind, _, _, _), Depth) :-
    (   Kind == pddl
    ->  Depth = 1000
    ;   Depth = 30
    ).

task_search_options(task(pddl, _, _, _), Options) :-
    pddl_search_options(Options).
task_search_options(task(prolog, _, _, _), [portfolio(Portfolio)]) :-
    task_portfolio(task(prolog, _, _, _), Portfolio).

%!  task_portfolio(+Task, -Strategies) is det.
%
%   The strategies `plan` searches with by default, and the agent's
%   fallback: for a PDDL task those of pop:pddl_search_options/1; for a
%   Prolog domain, as there, forward chaining first (search(forward),
%   turns of 100,000 plans generated; it applies to a plan without
%   steps, the agent's fallback, and is left out of a repair), then
%   pop.pl's default (A*, h_add, LCFR), ZLIFO and h_FF, turns of 2,000.
%   On the twenty random blocks worlds of bench/bench_agent.py (seeds
%   1900-09 and 2100-09) the default alone plans 13 within 3,000
%   expansions, ZLIFO 16, h_FF 14, the three in turns 18, forward
%   chaining all 20 in at most 23 (bench/results/agent-2.md).

task_portfolio(task(pddl, _, _, _), Portfolio) :-
    pddl_search_options(Options),
    memberchk(portfolio(Portfolio), Options).
task_portfolio(task(prolog, _, _, _),
               [[search(forward), slice(100000)], [], [flaw_order(zlifo)], [heuristic(ff)]]).

%   The agent's cycle: of the 0.2 s a reply may take (the target of
%   bench/bench_agent.py, p99), 0.1 s for the search leaves room for
%   reading the line, repairing the plan, writing the reply and the one
%   expansion that may run past the deadline.
agent_cycle_time(0.1).

no_plan_message(exhausted, Depth, _, M) :-
    format(string(M), "none within the depth bound of ~d steps", [Depth]).
no_plan_message(time_limit, _, Limits, M) :-
    memberchk(time_limit(T), Limits),
    format(string(M), "time limit of ~w s reached", [T]).
no_plan_message(max_nodes, _, Limits, M) :-
    memberchk(max_nodes(N), Limits),
    format(string(M), "node limit of ~d reached", [N]).

agent_command(Options, 0) :-
    Task = task(_, Domain, _, Goals),
    task(Options, Task),
    option(depth(Depth), Options, 12),
    option(max_nodes(Nodes), Options, inf),
    agent_cycle_time(Default),
    number_option(Options, cycle_time, 0, Default, T0),
    (   T0 == none
    ->  T = inf
    ;   T = T0
    ),
    task_portfolio(Task, Portfolio),
    continuouspop_init(Domain, [ goals(Goals), max_nodes(Nodes), time_limit(T),
                                 portfolio(Portfolio)
                               ]),
    set_stream(user_input, encoding(octet)),
    empty_plan(Plan0),
    agent_loop(Task, Depth, Plan0).

%   One reply for each line of stdin, whatever its bytes: stdin is read
%   as bytes up to each newline (a NUL byte is no end of line), and the
%   line is decoded as UTF-8 here, so a line that is not UTF-8 is one
%   unreadable line (noop and a message), not a warning of the stream.
agent_loop(Task, Depth, Plan0) :-
    read_line_to_codes(user_input, Bytes),
    (   Bytes == end_of_file
    ->  true
    ;   flag(cpop_agent_line, N, N + 1),
        Line is N + 1,
        catch(agent_bytes(Task, Depth, Line, Bytes, Plan0, Plan, Reply), E,
              ( message_text(E, Text),
                format(user_error, "cpop agent: ~s~n", [Text]),
                Plan = Plan0,
                Reply = "noop"
              )),
        format("~s~n", [Reply]),
        flush_output,
        agent_loop(Task, Depth, Plan)
    ).

%   A line is read as UTF-8 text with its blanks at either end
%   (space, tab, CR) left out; a control character other than a tab (a
%   NUL, an escape, a CR inside) is no part of a perception or a goal,
%   and makes the line unreadable.
agent_bytes(Task, Depth, Line, Bytes, Plan0, Plan, Reply) :-
    (   phrase(utf8_codes(Codes0), Bytes)
    ->  trimmed(Codes0, Codes),
        (   member(C, Codes),
            control_code(C)
        ->  format(string(Why), "the line holds the control character U+~|~`0t~16R~4+", [C]),
            unreadable(Line, Why, Plan0, Plan, Reply)
        ;   string_codes(Text, Codes),
            agent_line(Task, Depth, Text, Plan0, Plan, Reply)
        )
    ;   unreadable(Line, "the line is not UTF-8 text", Plan0, Plan, Reply)
    ).

unreadable(Line, Why, Plan, Plan, "noop") :-
    format(user_error, "cpop agent: stdin:~d: ~s~n", [Line, Why]).

trimmed(Codes0, Codes) :-
    phrase(blanks, Codes0, Codes1),
    reverse(Codes1, Reversed1),
    phrase(blanks, Reversed1, Reversed),
    reverse(Reversed, Codes).

blanks -->
    [C],
    { memberchk(C, [0' , 0'\t, 0'\r]) },
    !,
    blanks.
blanks -->
    [].

control_code(C) :-
    (   C < 0'\s,
        C =\= 0'\t
    ;   C =:= 0x7f
    ),
    !.

agent_line(Task, Depth, Line, Plan0, Plan, Reply) :-
    (   sub_string(Line, 0, _, After, "goal "),
        sub_string(Line, _, After, 0, GoalText)
    ->  parse_goals(Task, GoalText, Goals),
        add_goals(Goals),
        Plan = Plan0,
        Reply = "noop"
    ;   parse_perception(Task, Line, Percepts)
    ->  update_effects(Percepts),
        remove_flaw(Plan0, Depth, Plan, Action),
        format_action(Task, Action, Reply)
    ;   input_line_number(N),
        format(user_error, "cpop agent: stdin:~d: cannot read the line as a list of ground \c
                            atoms: ~q~n", [N, Line]),
        Plan = Plan0,
        Reply = "noop"
    ).
