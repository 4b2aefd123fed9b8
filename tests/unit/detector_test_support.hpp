#pragma once
// What the cort-detector and cort-reid backend tests share: their class table, the message of
// what a call throws, and the ONNX models a tests/support script generates.

#include <exception>
#include <filesystem>
#include <functional>
#include <string>

#include "cort/tracker/class_names.hpp"
#include "integration/run_command.hpp"
#include "support/thrown_message.hpp"

namespace cort::detector::test_support {

inline const ClassNames& classes() {
  static const ClassNames names({"Car", "Pedestrian", "Cyclist"});
  return names;
}

// What `f` throws, or "" when it returns.
inline std::string errorOf(const std::function<void()>& f) { return cort::testing::thrownMessage(f); }

// The folder (scratch `name`) of the models tests/support/`script` writes with Debian's
// /usr/bin/python3 (python3-onnx), or empty when it cannot import onnx: the caller skips then.
inline std::filesystem::path generatedModels(const std::string& script, const std::string& name) {
  const std::filesystem::path dir = testing::scratchDir(name);
  const auto r = testing::runCommand("/usr/bin/python3 " + std::string(CORT_SOURCE_DIR) + "/tests/support/" + script +
                                     " " + dir.string());
  return r.exit_code == 0 ? dir : std::filesystem::path();
}

}  // namespace cort::detector::test_support
