// readPointRcnnSequence: the per-class PointRCNN files of one sequence (cort-track's KITTI dev
// split input). The input holds up to three files separated by NUL bytes, for Pedestrian/, Car/
// and Cyclist/ in that order; an empty part is a class file that does not exist.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

namespace {

namespace fs = std::filesystem;

// A folder of its own under $TMPDIR for this process's files, removed at exit.
const fs::path& root() {
  static const fs::path path = [] {
    std::string pattern = (fs::temp_directory_path() / "cort-fuzz-pointrcnn-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    std::atexit([] { std::error_code ignored; fs::remove_all(root(), ignored); });
    for (const char* folder : {"Pedestrian", "Car", "Cyclist"}) fs::create_directory(fs::path(pattern) / folder);
    return fs::path(pattern);
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const cort::ClassNames classes(cort::config::loadConfigOrPreset("kitti").tracker.classes);
  const auto parts = cort::fuzz::splitParts(data, size, 3);
  const char* const folders[] = {"Pedestrian", "Car", "Cyclist"};
  for (std::size_t i = 0; i < 3; ++i) {
    const fs::path file = root() / folders[i] / "0000.txt";
    if (i < parts.size() && !parts[i].empty()) {
      std::ofstream(file, std::ios::binary | std::ios::trunc).write(parts[i].data(), parts[i].size());
    } else {
      fs::remove(file);
    }
  }
  try {
    const cort::io::DetectionSequence sequence = cort::io::readPointRcnnSequence(root().string(), "0000", classes);
    cort::fuzz::checkSequence(sequence, classes);
    for (const cort::Frame& frame : sequence.frames)
      for (const cort::Detection& d : frame.detections)
        cort::fuzz::expect(d.score >= 0.0f && d.score <= 1.0f,
                           "PointRCNN score mapped into [0, 1]");
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
