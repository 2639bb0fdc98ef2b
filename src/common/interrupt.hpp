#pragma once
// The one interrupt flag of a jamlab process: SIGINT and SIGTERM set it, and every loop that
// may be stopped reads it between its steps (a run after each step, a sweep between its
// workers' exits, `--slurm --wait` between its queries). A signal handler may safely touch
// nothing but a sig_atomic_t, so that is all the handler does.

#include <sys/types.h>

namespace jamlab::interrupt {

// What a second SIGINT or SIGTERM does once the first has set the flag, and what a call
// waiting when one comes does.
enum class SecondSignal {
  // SA_RESETHAND: the signal's default action, at once (a run stuck in a step). SA_RESTART:
  // a call waiting (a step on sumo-gui's socket) resumes, the run stopping after its step.
  kills,
  // Caught as the first was: the loop ends by itself (a sweep stopping its workers). No
  // SA_RESTART: a call waiting (waitpid for a worker) fails with EINTR, so that the loop sees
  // the flag at once, not when a worker next ends (a signal to the sweep alone, as a
  // notebook's interrupt sends it to the Python module's).
  is_caught,
  // Caught as the first was, a call waiting resumes (SA_RESTART): a sweep's worker. Ctrl-C
  // in the terminal or a Slurm cancel signals the sweep and its workers at once, and the
  // sweep passes the signal on, so a worker may get it twice; it stops after its step all the
  // same, saying so, and removes its partial directory. A worker stuck in a step is ended by
  // its sweep (a second signal to the sweep kills its workers).
  repeats_are_caught,
};

// Clears the flag, installs the handler for SIGINT and SIGTERM and unblocks them: one that
// came while they were blocked (a sweep's worker starting) is caught now.
void install(SecondSignal second);

// The signal that asked to stop (SIGINT or SIGTERM), 0 while none has.
int signal();
inline bool requested() { return signal() != 0; }

// How many SIGINT and SIGTERM have come since install (a second one may escalate).
int count();

// fork() with SIGINT and SIGTERM blocked in the child until it installs its handler (install
// unblocks them), so that one coming sooner waits for it; the parent's mask is as it was.
pid_t forkHoldingInterrupts();

// While a process is named (0: none), the handler also passes each SIGINT and SIGTERM on to
// it, with no window between a check and a wait to lose one (the sweep server's request).
void passOnTo(pid_t pid);

}  // namespace jamlab::interrupt
