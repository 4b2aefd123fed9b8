// readPointRcnnSequence: the per-class PointRCNN files of one sequence (cort-track's KITTI dev
// split input). The input holds up to three files separated by NUL bytes, for Pedestrian/, Car/
// and Cyclist/ in that order; an empty part is a class file that does not exist.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "fuzz_input.hpp"
#include "postconditions.hpp"

namespace {

namespace fs = std::filesystem;

const char* const kFolders[] = {"Pedestrian", "Car", "Cyclist"};

// A folder of its own under $TMPDIR whose <Class>/0000.txt are symbolic links to in-memory
// files, present or not as the input says; removed at exit.
class PointRcnnRoot {
 public:
  PointRcnnRoot() {
    std::string pattern = (fs::temp_directory_path() / "cort-fuzz-pointrcnn-XXXXXX").string();
    if (::mkdtemp(pattern.data()) == nullptr) std::abort();
    root_ = pattern;
    for (const char* folder : kFolders) fs::create_directory(root_ / folder);
  }
  ~PointRcnnRoot() {
    std::error_code ignored;
    fs::remove_all(root_, ignored);
  }

  // Class file i holds `contents`, or does not exist when it is empty.
  void set(std::size_t i, std::string_view contents) {
    const fs::path link = root_ / kFolders[i] / "0000.txt";
    if (!contents.empty()) files_[i].write(contents);
    if (contents.empty() == present_[i]) {
      if (present_[i]) fs::remove(link); else fs::create_symlink(files_[i].path(), link);
      present_[i] = !present_[i];
    }
  }
  std::string path() const { return root_.string(); }

 private:
  fs::path root_;
  cort::fuzz::InputFile files_[3];
  bool present_[3] = {false, false, false};
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static PointRcnnRoot root;
  static const cort::ClassNames classes(cort::config::loadConfigOrPreset("kitti").tracker.classes);
  const auto parts = cort::fuzz::splitParts(data, size, 3);
  for (std::size_t i = 0; i < 3; ++i) root.set(i, i < parts.size() ? parts[i] : std::string_view());
  try {
    const cort::io::DetectionSequence sequence = cort::io::readPointRcnnSequence(root.path(), "0000", classes);
    cort::fuzz::checkSequence(sequence, classes);
    for (const cort::Frame& frame : sequence.frames)
      for (const cort::Detection& d : frame.detections)
        cort::fuzz::expect(d.score >= 0.0f && d.score <= 1.0f, "PointRCNN score mapped into [0, 1]");
  } catch (const cort::io::ParseError&) {
  }
  return 0;
}
