#pragma once
// A tool's own output file written whole (cort-eval --json/--csv, cort-config reference --update,
// cort-synth's scene, cort-bench --ratios_out): created, filled by `write`, closed, and checked
// after the close. A stream reports a full disk only when its buffer is flushed, so checking
// before the close lets `--json /dev/full` exit 0 with nothing written. Result files
// (result_writer.hpp) and --stats (stats_file.hpp) are opened early instead and check the same way.

#include <filesystem>
#include <functional>
#include <iosfwd>

namespace cort::app {

// Throws std::runtime_error "<path>: cannot write" when the file cannot be created or any write,
// the last flush included, failed.
void writeFile(const std::filesystem::path& path, const std::function<void(std::ostream&)>& write);

// Flushes stdout (C and C++ streams) and throws std::runtime_error when anything written to it
// failed: `cort-config schema > /dev/full` must not exit 0. runMain() calls it after the body.
void flushStandardOutput();

}  // namespace cort::app
