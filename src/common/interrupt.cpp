#include "common/interrupt.hpp"

#include <csignal>

namespace jamlab::interrupt {
namespace {

volatile std::sig_atomic_t interrupt_signal = 0;

extern "C" void onInterrupt(int signal) { interrupt_signal = signal; }

}  // namespace

void install(SecondSignal second) {
  interrupt_signal = 0;
  struct sigaction action {};
  action.sa_handler = onInterrupt;
  sigemptyset(&action.sa_mask);
  action.sa_flags = second == SecondSignal::kills ? SA_RESTART | SA_RESETHAND : 0;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

int signal() { return interrupt_signal; }

}  // namespace jamlab::interrupt
