// sim::SignalGuard: SIGINT/SIGTERM noted for the run loop.
#include "swarmdrive/sim/signal_guard.hpp"

#include <atomic>
#include <csignal>

namespace swarmdrive::sim {
namespace {

std::atomic<int> g_signal{0};
extern "C" void on_signal(int sig) {
  g_signal.store(sig);
}

}  // namespace

SignalGuard::SignalGuard() {
  g_signal.store(0);
  old_int_ = std::signal(SIGINT, on_signal);
  old_term_ = std::signal(SIGTERM, on_signal);
}

SignalGuard::~SignalGuard() {
  std::signal(SIGINT, old_int_);
  std::signal(SIGTERM, old_term_);
}

int SignalGuard::received() {
  return g_signal.load();
}

}  // namespace swarmdrive::sim
