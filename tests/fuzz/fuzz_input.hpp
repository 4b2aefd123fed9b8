#pragma once
// Turning libFuzzer's bytes into what the parsers read: files (the readers take paths), and inputs
// made of several parts.

#include <sys/mman.h>
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

namespace cort::fuzz {

// A file in memory (memfd) whose contents each input replaces; path() is /proc/self/fd/N, which
// the readers open like any file. No disk I/O per execution, and nothing left behind.
class InputFile {
 public:
  InputFile() : fd_(::memfd_create("cort-fuzz-input", 0)) {
    if (fd_ < 0) {
      std::perror("memfd_create");
      std::abort();
    }
    path_ = "/proc/self/fd/" + std::to_string(fd_);
  }
  InputFile(const InputFile&) = delete;
  InputFile& operator=(const InputFile&) = delete;
  ~InputFile() { ::close(fd_); }

  const std::string& write(std::string_view contents) {
    if (::ftruncate(fd_, 0) != 0 ||
        ::pwrite(fd_, contents.data(), contents.size(), 0) != static_cast<ssize_t>(contents.size())) {
      std::perror("memfd write");
      std::abort();
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  int fd_;
  std::string path_;
};

// An input of several files: the parts are separated by a NUL byte (seeds are made with
// `cat a; printf '\0'; cat b`). At most `max_parts` parts: NUL bytes in the last one are its own.
inline std::vector<std::string_view> splitParts(const std::uint8_t* data, std::size_t size, std::size_t max_parts) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  std::vector<std::string_view> parts;
  while (parts.size() + 1 < max_parts) {
    const std::size_t nul = rest.find('\0');
    if (nul == std::string_view::npos) break;
    parts.push_back(rest.substr(0, nul));
    rest.remove_prefix(nul + 1);
  }
  parts.push_back(rest);
  return parts;
}

}  // namespace cort::fuzz
