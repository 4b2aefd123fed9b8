#pragma once
// SIGINT / SIGTERM turn into a flag that main loops poll, so a process stopped with Ctrl-C or
// `kill` runs its destructors and deletes its participant. A process that dies inside the
// signal leaves fastrtps_* and sem.fastrtps_* files in /dev/shm.

namespace cort::dds {

// Installs the handlers (idempotent). After the first signal, shutdownRequested() is true;
// a second one terminates the process at once, so a stuck process can still be stopped.
void installShutdownHandlers();

bool shutdownRequested();

// For tests and for tools that stop themselves (e.g. after --count messages).
void requestShutdown();

}  // namespace cort::dds
