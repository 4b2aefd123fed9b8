#include "cort/dds/stale_shared_memory.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cctype>
#include <cstring>
#include <string>
#include <vector>

namespace cort::dds {

namespace {

constexpr const char* kLockSuffix = "_el";

bool endsWith(const std::string& s, const char* suffix) {
  const std::size_t n = std::strlen(suffix);
  return s.size() >= n && s.compare(s.size() - n, n, suffix) == 0;
}

bool allOf(const std::string& s, std::size_t from, int (*is)(int)) {
  if (from >= s.size()) return false;
  for (std::size_t i = from; i < s.size(); ++i)
    if (!is(static_cast<unsigned char>(s[i]))) return false;
  return true;
}

// A regular file of this user in `dir` (not a link).
bool ownRegularFile(int dir, const std::string& name) {
  struct stat st {};
  return fstatat(dir, name.c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0 && S_ISREG(st.st_mode) && st.st_uid == geteuid();
}

// Whether the lock file's owner is gone: its flock can be taken. The lock is kept (the fd stays
// open) until the files are removed, so that no process starting meanwhile takes them over.
int takeAbandonedLock(int dir, const std::string& lock) {
  if (!ownRegularFile(dir, lock)) return -1;
  const int fd = openat(dir, lock.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return -1;
  if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
    close(fd);
    return -1;
  }
  return fd;
}

void removeIfOwn(int dir, const std::string& name) {
  if (ownRegularFile(dir, name)) unlinkat(dir, name.c_str(), 0);
}

}  // namespace

StaleSharedMemory removeStaleSharedMemory(const std::string& path, int domain) noexcept {
  StaleSharedMemory removed;
  try {
    DIR* dir = opendir(path.c_str());
    if (dir == nullptr) return removed;
    std::vector<std::string> locks, ports;
    while (const dirent* entry = readdir(dir)) {
      const std::string name = entry->d_name;
      if (name.rfind("fastrtps_", 0) != 0) continue;
      (endsWith(name, kLockSuffix) ? locks : ports).push_back(name);
    }
    const int fd = dirfd(dir);
    if (domain >= 0) {
      const long first = 7400L + 250L * domain;
      for (const std::string& port : ports) {
        const std::string id = port.substr(std::strlen("fastrtps_"));
        if (id.rfind("port", 0) != 0 || !allOf(id, 4, ::isdigit) || id.size() > 9) continue;
        const long number = std::stol(id.substr(4));
        if (number < first || number >= first + 250) continue;
        struct stat st {};
        if (fstatat(fd, (port + kLockSuffix).c_str(), &st, AT_SYMLINK_NOFOLLOW) == 0) continue;  // listened on
        if (!ownRegularFile(fd, port)) continue;
        unlinkat(fd, port.c_str(), 0);  // (checked just above)
        removeIfOwn(fd, "sem." + port + "_mutex");
        ++removed.ports;
      }
    }
    for (const std::string& lock : locks) {
      const std::string base = lock.substr(0, lock.size() - std::strlen(kLockSuffix));
      const std::string id = base.substr(std::strlen("fastrtps_"));
      const bool port = id.rfind("port", 0) == 0 && allOf(id, 4, ::isdigit);
      const bool segment = !port && id.size() == 16 && allOf(id, 0, ::isxdigit);
      if (!port && !segment) continue;
      const int held = takeAbandonedLock(fd, lock);
      if (held < 0) continue;
      removeIfOwn(fd, base);
      if (port) removeIfOwn(fd, "sem." + base + "_mutex");
      removeIfOwn(fd, lock);
      close(held);
      ++(port ? removed.ports : removed.segments);
    }
    closedir(dir);
  } catch (...) {
    // (Only an allocation can throw here.) What was removed so far stays counted.
  }
  return removed;
}

}  // namespace cort::dds
