#include <string>
#include <utility>

#include "cort/io/sequence.hpp"

namespace cort::io {

namespace {

// "FILE:LINE: message", the form compilers use, so editors and terminals can jump to the row.
std::string locate(const std::string& file, std::size_t line, const std::string& message) {
  std::string where = file;
  if (line > 0) where += ":" + std::to_string(line);
  return where + ": " + message;
}

}  // namespace

ParseError::ParseError(std::string file, std::size_t line, const std::string& message)
    : std::runtime_error(locate(file, line, message)), file_(std::move(file)), line_(line) {}

}  // namespace cort::io
