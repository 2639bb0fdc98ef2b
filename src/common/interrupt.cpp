#include "common/interrupt.hpp"

#include <csignal>

namespace jamlab::interrupt {
namespace {

volatile std::sig_atomic_t interrupt_signal = 0;
volatile std::sig_atomic_t interrupt_count = 0;

// SIGINT and SIGTERM are both blocked while it runs, so the count never loses one.
extern "C" void onInterrupt(int signal) {
  interrupt_signal = signal;
  interrupt_count = interrupt_count + 1;
}

}  // namespace

void install(SecondSignal second) {
  interrupt_signal = 0;
  interrupt_count = 0;
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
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

}  // namespace jamlab::interrupt
