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
      thread_realtime(-Prio)  0 when the calling thread is scheduled
                              normally (SCHED_OTHER), else its
                              SCHED_FIFO priority (1..99)
      set_thread_realtime(+Prio)
                              0: back to SCHED_OTHER; 1..99: SCHED_FIFO
                              at that priority (needs CAP_SYS_NICE or an
                              RLIMIT_RTPRIO allowance).  team.pl gives it
                              to a controller thread: a thread woken by
                              a frame then runs at once instead of
                              waiting out another thread's time slice,
                              which on 2 busy cores costs milliseconds.
                              Threads the caller creates afterwards
                              inherit the policy; agent.pl's planners
                              put themselves back to SCHED_OTHER.

    A failure of the system call raises
    error(system_error(Call, Message), _), Message strerror's text.
*/

#define _GNU_SOURCE
#include <SWI-Prolog.h>
#include <errno.h>
#include <string.h>
#include <sched.h>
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

static foreign_t
pl_thread_realtime(term_t prio)
{ int policy = sched_getscheduler(own_tid());
  struct sched_param param;

  if ( policy == -1 )
    return raise_system_error("sched_getscheduler", errno);
  if ( policy != SCHED_FIFO && policy != SCHED_RR )
    return PL_unify_integer(prio, 0);
  if ( sched_getparam(own_tid(), &param) != 0 )
    return raise_system_error("sched_getparam", errno);
  return PL_unify_integer(prio, param.sched_priority);
}

static foreign_t
pl_set_thread_realtime(term_t prio)
{ int value;
  struct sched_param param;
  int policy;

  if ( !PL_get_integer_ex(prio, &value) )
    return FALSE;
  if ( value < 0 || value > 99 )
    return PL_domain_error("realtime_priority", prio);
  memset(&param, 0, sizeof(param));
  param.sched_priority = value;
  policy = value == 0 ? SCHED_OTHER : SCHED_FIFO;
  if ( sched_setscheduler(own_tid(), policy, &param) != 0 )
    return raise_system_error("sched_setscheduler", errno);
  return TRUE;
}

install_t
install_cpop_sched(void)
{ PL_register_foreign("thread_nice", 1, pl_thread_nice, 0);
  PL_register_foreign("set_thread_nice", 1, pl_set_thread_nice, 0);
  PL_register_foreign("thread_realtime", 1, pl_thread_realtime, 0);
  PL_register_foreign("set_thread_realtime", 1, pl_set_thread_realtime, 0);
}
