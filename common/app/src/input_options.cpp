#include "cort/app/input_options.hpp"

#include <CLI/CLI.hpp>

#include "cort/app/common_options.hpp"

namespace cort::app {

void addInputOptions(CLI::App& app, InputOptions& options) {
  app.add_option("input", options.path, "Detections: a file, a sequence folder or a folder of sequences")->required();
  app.add_option("--format", options.format, "Input layout: auto, kitti, mot, pointrcnn")
      ->capture_default_str()
      ->check(CLI::IsMember({"auto", "kitti", "mot", "pointrcnn"}));
  app.add_option("-e,--embeddings", options.embeddings, "Embeddings CSV, or a folder of <sequence>.csv");
  app.add_option("-s,--sequences", options.sequences, "Only these sequences (comma list)");
}

std::vector<SequenceInput> discoverInputs(const InputOptions& options, std::vector<std::string>& notes) {
  return discoverSequences(options.path, parseInputFormat(options.format), splitList(options.sequences),
                           options.embeddings, notes);
}

}  // namespace cort::app
