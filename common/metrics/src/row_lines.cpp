#include "row_lines.hpp"

#include <fstream>
#include <iterator>
#include <string_view>

namespace cort::metrics::detail {

namespace {
bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }
}  // namespace

std::size_t physicalLineOfRow(const std::string& path, std::size_t row_index) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return 0;
  const std::string contents((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::string_view text = contents;
  if (text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
  std::size_t line_number = 0;
  std::size_t rows_seen = 0;
  std::size_t begin = 0;
  while (begin < text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string_view::npos) end = text.size();
    ++line_number;
    bool blank = true;
    for (std::size_t i = begin; i < end && blank; ++i) blank = isBlank(text[i]);
    if (!blank) {
      if (rows_seen == row_index) return line_number;
      ++rows_seen;
    }
    begin = end + 1;
  }
  return 0;
}

}  // namespace cort::metrics::detail
