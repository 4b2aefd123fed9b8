#pragma once
// Fast DDS 2.9's shared-memory files are readable by every local user: boost.interprocess
// creates each segment (/dev/shm/fastrtps_<id>, fastrtps_port<N>) with shm_open and then
// fchmod(0644), whatever the umask; its lock files (_el, _sl: open 0666) and semaphores
// (sem.fastrtps_*: sem_open 0644) follow the umask. A local user could map a segment and read
// every sample that passes through it. Participant therefore calls this right after creating
// its participant, which is when Fast DDS creates this process's segments and ports
// (deploy/security/README.md: what remains, and a private /dev/shm for none at all).

#include <cstddef>

namespace cort::dds {

// Removes the group and other permission bits from every Fast DDS file in /dev/shm that this
// user owns (fastrtps_*, sem.fastrtps_*, fast_datasharing_*), which includes this process's.
// Files of other users, and files that vanish meanwhile, are left alone. Returns how many files
// it changed. Never throws.
std::size_t restrictSharedMemoryFiles() noexcept;

}  // namespace cort::dds
