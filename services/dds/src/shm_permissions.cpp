#include "cort/dds/shm_permissions.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstring>
#include <string>

namespace cort::dds {

namespace {
// Fast DDS's names: the SHM transport's segments and ports (SharedMemManager, SharedMemGlobal),
// their semaphores, and data-sharing segments (DataSharing/).
bool isFastDdsFile(const char* name) {
  for (const char* prefix : {"fastrtps_", "sem.fastrtps_", "fast_datasharing_", "sem.fast_datasharing_"})
    if (std::strncmp(name, prefix, std::strlen(prefix)) == 0) return true;
  return false;
}
}  // namespace

std::size_t restrictSharedMemoryFiles() noexcept {
  constexpr const char* kDir = "/dev/shm";  // glibc's shm_open directory, as Fast DDS's SharedDir
  DIR* dir = opendir(kDir);
  if (dir == nullptr) return 0;
  const uid_t me = geteuid();
  std::size_t changed = 0;
  while (const dirent* entry = readdir(dir)) {
    if (!isFastDdsFile(entry->d_name)) continue;
    struct stat st {};
    // Relative to the directory and without following links: never chmod anything outside it.
    if (fstatat(dirfd(dir), entry->d_name, &st, AT_SYMLINK_NOFOLLOW) != 0 || !S_ISREG(st.st_mode)) continue;
    if (st.st_uid != me || (st.st_mode & (S_IRWXG | S_IRWXO)) == 0) continue;
    if (fchmodat(dirfd(dir), entry->d_name, st.st_mode & S_IRWXU, 0) == 0) ++changed;
  }
  closedir(dir);
  return changed;
}

}  // namespace cort::dds
