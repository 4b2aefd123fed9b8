#pragma once
// What a CORT process tells systemd when it runs as a Type=notify unit (deploy/systemd): sd_notify(3)
// READY=1 once it is ready (each process says what that means: docs/operating.md) and STOPPING=1
// when it begins to stop, each with a STATUS= line. Without $NOTIFY_SOCKET (not started by
// systemd) every call does nothing. A notice that cannot be sent is logged once on stderr, never
// fatal.

#include <string>

namespace cort::systemd {

void notifyReady(const std::string& status);
void notifyStopping(const std::string& status);

}  // namespace cort::systemd
