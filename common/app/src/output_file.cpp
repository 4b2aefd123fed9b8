#include "cort/app/output_file.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <stdexcept>

namespace cort::app {

void writeFile(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(path.string() + ": cannot create the file");
  write(out);
  out.close();
  if (!out) throw std::runtime_error(path.string() + ": cannot write");
}

void flushStandardOutput() {
  std::cout.flush();
  const bool failed = !std::cout || std::fflush(stdout) != 0 || std::ferror(stdout) != 0;
  if (failed) throw std::runtime_error("standard output: write failed");
}

}  // namespace cort::app
