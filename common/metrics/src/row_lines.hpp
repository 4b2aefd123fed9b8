#pragma once
// Internal: where a row returned by a cort_io reader sits in its file, for error messages.

#include <cstddef>
#include <string>

namespace cort::metrics::detail {

// The 1-based physical line of the row_index-th (0-based) non-blank line of `path`, counted the
// way cort_io's readers count rows (blank = only spaces, tabs and CR; a UTF-8 BOM is skipped).
// 0 when the file cannot be read or has fewer rows. Only called on the error path.
std::size_t physicalLineOfRow(const std::string& path, std::size_t row_index);

}  // namespace cort::metrics::detail
