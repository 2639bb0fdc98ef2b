#include "common/interrupt.hpp"

#include <unistd.h>

#include <csignal>

namespace jamlab::interrupt {
namespace {

volatile std::sig_atomic_t interrupt_signal = 0;
volatile std::sig_atomic_t interrupt_count = 0;
volatile std::sig_atomic_t pass_on_to = 0;  // a pid_t

// SIGINT and SIGTERM are both blocked while it runs, so the count never loses one.
extern "C" void onInterrupt(int signal) {
  interrupt_signal = signal;
  interrupt_count = interrupt_count + 1;
  if (pass_on_to > 0) kill(static_cast<pid_t>(pass_on_to), signal);
}

sigset_t interrupts() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

void install(SecondSignal second) {
  interrupt_signal = 0;
  interrupt_count = 0;
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  action.sa_mask = interrupts();
  switch (second) {
    case SecondSignal::kills: action.sa_flags = SA_RESTART | SA_RESETHAND; break;
    case SecondSignal::is_caught: action.sa_flags = 0; break;
    case SecondSignal::repeats_are_caught: action.sa_flags = SA_RESTART; break;
  }
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  sigprocmask(SIG_UNBLOCK, &action.sa_mask, nullptr);
}

int signal() { return interrupt_signal; }

int count() { return interrupt_count; }

pid_t forkHoldingInterrupts() {
  const sigset_t held = interrupts();
  sigset_t previous;
  sigprocmask(SIG_BLOCK, &held, &previous);
  const pid_t pid = fork();
  if (pid != 0) sigprocmask(SIG_SETMASK, &previous, nullptr);
  return pid;
}

void passOnTo(pid_t pid) { pass_on_to = pid; }

}  // namespace jamlab::interrupt
