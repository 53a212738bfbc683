/*  cpop_sched.c: the scheduling priority of the calling OS thread.

    On Linux setpriority(PRIO_PROCESS, tid, nice) with the thread id of
    gettid() sets the nice value of that one thread, not of the whole
    process.  agent.pl uses it to run planner threads below the team's
    controller thread (asynchronous play on a 2-core machine: the
    controller answering a frame must not wait for a core its own
    planners hold).

      thread_nice(-Nice)      the nice value of the calling thread
      set_thread_nice(+Nice)  make it Nice (-20..19); raising it is
                              always allowed, lowering it needs
                              CAP_SYS_NICE

    A failure of the system call raises
    error(system_error(Call, Message), _), Message strerror's text.
*/

#define _GNU_SOURCE
#include <SWI-Prolog.h>
#include <errno.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

static pid_t
own_tid(void)
{ return (pid_t)syscall(SYS_gettid);
}

static foreign_t
raise_system_error(const char *call, int err)
{ term_t ex = PL_new_term_ref();
  term_t inner = PL_new_term_ref();

  if ( PL_unify_term(inner,
                     PL_FUNCTOR_CHARS, "system_error", 2,
                       PL_CHARS, call,
                       PL_CHARS, strerror(err)) &&
       PL_unify_term(ex,
                     PL_FUNCTOR_CHARS, "error", 2,
                       PL_TERM, inner,
                       PL_VARIABLE) )
    return PL_raise_exception(ex);
  return FALSE;
}

static foreign_t
pl_thread_nice(term_t nice)
{ int value;

  errno = 0;
  value = getpriority(PRIO_PROCESS, (id_t)own_tid());
  if ( value == -1 && errno != 0 )
    return raise_system_error("getpriority", errno);
  return PL_unify_integer(nice, value);
}

static foreign_t
pl_set_thread_nice(term_t nice)
{ int value;

  if ( !PL_get_integer_ex(nice, &value) )
    return FALSE;
  if ( value < -20 || value > 19 )
    return PL_domain_error("nice_value", nice);
  if ( setpriority(PRIO_PROCESS, (id_t)own_tid(), value) != 0 )
    return raise_system_error("setpriority", errno);
  return TRUE;
}

install_t
install_cpop_sched(void)
{ PL_register_foreign("thread_nice", 1, pl_thread_nice, 0);
  PL_register_foreign("set_thread_nice", 1, pl_set_thread_nice, 0);
}
