#include "cort/dds/message_keys.hpp"

#include <cstdio>
#include <stdexcept>

namespace cort::dds {

namespace {

bool isControl(char c) {
  const auto byte = static_cast<unsigned char>(c);
  return byte < 0x20 || byte == 0x7f;
}

// Why `key` cannot be a key bounded by `bound`, or "".
std::string keyProblem(std::string_view key, std::size_t bound) {
  if (key.empty()) return "is empty";
  if (key.size() > bound)
    return "is " + std::to_string(key.size()) + " bytes, longer than the bound of " + std::to_string(bound);
  for (std::size_t i = 0; i < key.size(); ++i) {
    if (isControl(key[i])) {
      char byte[8];
      std::snprintf(byte, sizeof(byte), "0x%02x", static_cast<unsigned>(static_cast<unsigned char>(key[i])));
      return "holds a control character (byte " + std::string(byte) + " at " + std::to_string(i) + ")";
    }
  }
  return {};
}

}  // namespace

std::string streamNameProblem(std::string_view name) { return keyProblem(name, kMaxStreamName); }

void checkStreamName(std::string_view name, const std::string& what) {
  const std::string problem = streamNameProblem(name);
  if (!problem.empty()) throw std::invalid_argument(what + " '" + printable(name) + "' " + problem);
}

std::string processKeyProblem(std::string_view key) { return keyProblem(key, kMaxProcessKey); }

void checkProcessKey(std::string_view key, const char* field) {
  const std::string problem = processKeyProblem(key);
  if (!problem.empty()) throw std::invalid_argument(std::string(field) + " '" + printable(key) + "' " + problem);
}

std::string printable(std::string_view text, std::size_t max) {
  std::string out;
  const std::size_t shown = text.size() > max ? max : text.size();
  for (std::size_t i = 0; i < shown; ++i) {
    if (isControl(text[i])) {
      char escaped[8];
      std::snprintf(escaped, sizeof(escaped), "\\x%02x", static_cast<unsigned>(static_cast<unsigned char>(text[i])));
      out += escaped;
    } else {
      out += text[i];
    }
  }
  if (shown < text.size()) out += "... (" + std::to_string(text.size()) + " bytes)";
  return out;
}

}  // namespace cort::dds
