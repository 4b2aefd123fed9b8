#pragma once
// SIGINT / SIGTERM turn into a flag that main loops poll, so a process stopped with Ctrl-C or
// `kill` runs its destructors and deletes its participant. A process that dies inside the
// signal leaves fastrtps_* and sem.fastrtps_* files in /dev/shm.

namespace cort::dds {

// Installs the handlers (idempotent). After the first signal, shutdownRequested() is true;
// a second one terminates the process at once, so a stuck process can still be stopped.
void installShutdownHandlers();

// SIGHUP turns into the same flag, every time, never terminating at once: a process whose parent
// set SIGHUP as its parent-death signal (cort-tracker's spawned cort-solvers) may get it more
// than once, since the kernel sends it again each time the orphan is handed to another of the
// dying parent's threads.
void installHangupHandler();

bool shutdownRequested();

// For tests and for tools that stop themselves (e.g. after --count messages).
void requestShutdown();

}  // namespace cort::dds
