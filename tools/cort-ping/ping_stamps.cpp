#include "ping_stamps.hpp"

#include <sys/mman.h>

#include <cerrno>
#include <cstring>
#include <new>
#include <stdexcept>
#include <string>

namespace cort::tools {

PingStamps::PingStamps(std::uint64_t count) : count_(count) {
  const std::size_t bytes = static_cast<std::size_t>(count > 0 ? count : 1) * sizeof(std::atomic<std::int64_t>);
  void* memory = ::mmap(nullptr, bytes, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
  if (memory == MAP_FAILED) throw std::runtime_error(std::string("mmap of the stamps: ") + std::strerror(errno));
  stamps_ = static_cast<std::atomic<std::int64_t>*>(memory);  // zero-filled by the kernel
}

PingStamps::~PingStamps() {
  ::munmap(stamps_, static_cast<std::size_t>(count_ > 0 ? count_ : 1) * sizeof(std::atomic<std::int64_t>));
}

void PingStamps::set(std::uint64_t index, std::int64_t stamp_ns) {
  if (index < count_) stamps_[index].store(stamp_ns, std::memory_order_release);
}

std::int64_t PingStamps::get(std::int64_t index) const {
  if (index < 0 || static_cast<std::uint64_t>(index) >= count_) return 0;
  return stamps_[index].load(std::memory_order_acquire);
}

}  // namespace cort::tools
