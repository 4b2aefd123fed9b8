#pragma once
// What a CORT process tells systemd when it runs as a Type=notify unit (deploy/systemd): sd_notify(3)
// READY=1 once it is ready (each process says what that means: docs/operating.md), STOPPING=1 when
// it begins to stop, STATUS= lines in between. Without $NOTIFY_SOCKET (not started by systemd)
// every call does nothing. A notice that cannot be sent is logged once on stderr, never fatal.

#include <string>

namespace cort::systemd {

// Whether $NOTIFY_SOCKET is set: whether the notices go anywhere.
bool notifySocketSet();

void notifyReady(const std::string& status);
void notifyStopping(const std::string& status);
void notifyStatus(const std::string& status);

}  // namespace cort::systemd
