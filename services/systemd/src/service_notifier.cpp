#include "cort/systemd/service_notifier.hpp"

#include <cstdlib>
#include <cstring>
#include <iostream>

#include <systemd/sd-daemon.h>

namespace cort::systemd {

namespace {

// STATUS= is one line: a newline would start another assignment.
std::string oneLine(std::string text) {
  for (char& c : text)
    if (c == '\n' || c == '\r') c = ' ';
  return text;
}

// Whether $NOTIFY_SOCKET is set: whether the notices go anywhere (and the warning has a socket
// to name).
bool notifySocketSet() {
  const char* socket = std::getenv("NOTIFY_SOCKET");
  return socket != nullptr && *socket != '\0';
}

void send(const std::string& state) {
  if (!notifySocketSet()) return;
  // unset_environment 0: the process's children (none today) could still notify.
  const int r = sd_notify(0, state.c_str());
  static bool reported = false;
  if (r < 0 && !reported) {
    reported = true;
    std::cerr << "cort: warning: cannot notify systemd through NOTIFY_SOCKET=" << std::getenv("NOTIFY_SOCKET") << ": "
              << std::strerror(-r) << "\n";
  }
}

}  // namespace

void notifyReady(const std::string& status) { send("READY=1\nSTATUS=" + oneLine(status)); }
void notifyStopping(const std::string& status) { send("STOPPING=1\nSTATUS=" + oneLine(status)); }

}  // namespace cort::systemd
