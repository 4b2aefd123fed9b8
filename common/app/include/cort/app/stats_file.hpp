#pragma once
// --stats FILE: a process's summary as JSON, for tests and scripts (tools/bench-pipeline.sh),
// which read figures from it and never from printed text:
//   {"tool": "cort-record", "version": "<version()>", <the summary's fields>}
// The file is opened when the process starts, so a path that cannot be written is an error
// before the run (exit 1), not after it; it is written when the run ends.

#include <fstream>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace cort::app {

class StatsFile {
 public:
  // An empty `path` is no --stats: write() does nothing. Throws std::runtime_error naming the
  // file when it cannot be created.
  StatsFile(const std::string& path, std::string tool);

  // Writes the summary (a JSON object) with "tool" and "version" added. Throws
  // std::runtime_error naming the file on failure.
  void write(const nlohmann::json& summary);

 private:
  std::string path_;
  std::string tool_;
  std::ofstream out_;
};

}  // namespace cort::app
