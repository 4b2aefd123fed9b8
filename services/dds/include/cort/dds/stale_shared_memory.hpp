#pragma once
// A process that dies without shutting down (SIGKILL, a crash) leaves its Fast DDS 2.9
// shared-memory files in /dev/shm: each segment (fastrtps_<16 hex>) and each port
// (fastrtps_port<N>, with its semaphore sem.fastrtps_port<N>_mutex) has an "_el" lock file that
// its owner holds locked (flock) while it is alive, so a lock that can be taken means the owner
// is gone. This is what eProsima's `fastdds shm clean` (Debian's fastdds-tools) does, written
// here so that a cort-solver spawned by cort-tracker can clean up after a tracker that was killed,
// and the tracker after a spawned solver that was (services/tracker/solver_processes.hpp).

#include <cstddef>
#include <string>

namespace cort::dds {

struct StaleSharedMemory {
  std::size_t segments = 0;  // segments removed (each: the segment and its lock file)
  std::size_t ports = 0;     // ports removed (each: the port, its lock file and its semaphore)
};

// Removes the Fast DDS segments and ports in `dir` whose owner is gone. Files of live processes
// (their lock is held), files of other users, links, and files that vanish meanwhile are left
// alone. With `domain` >= 0 it also removes that domain's ports (7400 + 250 x domain and up, RTPS's
// rule) that have no lock file at all: no process listens on them. Their listener shut down
// cleanly, but Fast DDS keeps a port while another process has it open, and a killed one never
// closes it. Never throws.
StaleSharedMemory removeStaleSharedMemory(const std::string& dir = "/dev/shm", int domain = -1) noexcept;

}  // namespace cort::dds
