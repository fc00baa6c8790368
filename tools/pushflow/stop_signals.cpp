#include "stop_signals.h"

#include <csignal>
#include <cstdlib>

namespace pushflow::cli {
namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};
struct sigaction g_previous_int, g_previous_term;

// Both signals are blocked while it runs (sa_mask), so the check and the two stores do not interleave.
extern "C" void on_stop_signal(int sig) {
  if (g_stop.load()) std::_Exit(128 + sig);  // the second one does not wait for the drain
  g_signal.store(sig);
  g_stop.store(true);
}

void install(int sig, struct sigaction* previous) {
  struct sigaction action = {};
  action.sa_handler = on_stop_signal;
  sigemptyset(&action.sa_mask);
  sigaddset(&action.sa_mask, SIGINT);
  sigaddset(&action.sa_mask, SIGTERM);
  action.sa_flags = SA_RESTART;  // reads and writes of the run go on; the executor polls the flag
  sigaction(sig, &action, previous);
}

}  // namespace

StopSignals::StopSignals() {
  g_stop.store(false);
  g_signal.store(0);
  install(SIGINT, &g_previous_int);
  install(SIGTERM, &g_previous_term);
}

StopSignals::~StopSignals() {
  sigaction(SIGINT, &g_previous_int, nullptr);
  sigaction(SIGTERM, &g_previous_term, nullptr);
}

const std::atomic<bool>* StopSignals::flag() const { return &g_stop; }

bool StopSignals::received() const { return g_stop.load(); }

int StopSignals::signal_number() const { return g_signal.load(); }

int StopSignals::exit_code() const { return received() ? 128 + signal_number() : 0; }

const char* StopSignals::signal_name() const {
  switch (signal_number()) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "";
  }
}

}  // namespace pushflow::cli
