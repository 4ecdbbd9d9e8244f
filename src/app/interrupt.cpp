#include "covsim/app/interrupt.hpp"

#include <signal.h>

#include <atomic>
#include <stdexcept>

#include "covsim/io/target_lock.hpp"

namespace covsim {
namespace {

volatile sig_atomic_t g_first = 0;
volatile sig_atomic_t g_count = 0;
volatile sig_atomic_t g_immediate_second = 1;
std::atomic<bool> g_installed{false};
struct sigaction g_old_int, g_old_term;

extern "C" void on_stop_signal(int sig) {
  if (g_count < 1000) g_count = g_count + 1;
  if (g_first == 0) {
    g_first = sig;
    return;
  }
  if (g_immediate_second != 0) {
    // The default action (termination by this signal) is what the user asked for twice.
    // The locks go first: a run ended this way leaves no lock to take over.
    release_locks_for_exit();
    ::signal(sig, SIG_DFL);
    ::raise(sig);
  }
}

}  // namespace

InterruptGuard::InterruptGuard(bool immediate_second) {
  if (g_installed.exchange(true)) throw std::logic_error("InterruptGuard: one at a time");
  g_first = 0;
  g_count = 0;
  g_immediate_second = immediate_second ? 1 : 0;
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  // Interrupted system calls resume: the loops poll interrupt_signal() between steps.
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &g_old_int);
  ::sigaction(SIGTERM, &sa, &g_old_term);
}

InterruptGuard::~InterruptGuard() {
  ::sigaction(SIGINT, &g_old_int, nullptr);
  ::sigaction(SIGTERM, &g_old_term, nullptr);
  g_installed = false;
}

int interrupt_signal() { return g_first; }

int interrupt_count() { return g_count; }

const char* signal_name(int sig) {
  switch (sig) {
    case SIGINT:
      return "SIGINT";
    case SIGTERM:
      return "SIGTERM";
    default:
      return "a signal";
  }
}

}  // namespace covsim
