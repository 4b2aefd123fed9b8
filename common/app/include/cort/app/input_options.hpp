#pragma once
// The input options of the tools that read detection sequences (cort-track, cort-replay):
//   INPUT                     a file, a sequence folder or a folder of sequences
//   --format auto|kitti|mot|pointrcnn
//   -e,--embeddings CSV|DIR   embeddings CSV, or a folder of <sequence>.csv
//   -s,--sequences A,B        only these sequences
// and their discovery (sequence_source.hpp).

#include <string>
#include <vector>

#include "cort/app/sequence_source.hpp"

namespace CLI {
class App;
}

namespace cort::app {

struct InputOptions {
  std::string path;
  std::string format = "auto";
  std::string embeddings;
  std::string sequences;  // comma list; empty = all
};

void addInputOptions(CLI::App& app, InputOptions& options);

// The sequences INPUT holds (at least one; throws std::runtime_error naming the path otherwise).
// `notes` receives the folders that were skipped and why.
std::vector<SequenceInput> discoverInputs(const InputOptions& options, std::vector<std::string>& notes);

}  // namespace cort::app
