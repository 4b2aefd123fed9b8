#include "cort/dds/shutdown_signal.hpp"

#include <atomic>
#include <csignal>

namespace cort::dds {

namespace {
// Lock-free atomics are async-signal-safe; that is all the handler touches.
std::atomic<bool> g_shutdown{false};
static_assert(std::atomic<bool>::is_always_lock_free);

extern "C" void onShutdownSignal(int signal) {
  // The second signal means "now": restore the default action and let it terminate us.
  if (g_shutdown.exchange(true)) {
    std::signal(signal, SIG_DFL);
    std::raise(signal);
  }
}
// Every time, and never "now": see installHangupHandler().
extern "C" void onHangupSignal(int) { g_shutdown.store(true); }
}  // namespace

void installHangupHandler() { std::signal(SIGHUP, onHangupSignal); }

void installShutdownHandlers() {
  std::signal(SIGINT, onShutdownSignal);
  std::signal(SIGTERM, onShutdownSignal);
}

bool shutdownRequested() { return g_shutdown.load(); }

void requestShutdown() { g_shutdown.store(true); }

}  // namespace cort::dds
