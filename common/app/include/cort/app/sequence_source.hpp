#pragma once
// Finds the sequences an input path holds and loads them: a KITTI-layout detection file or
// folder of them, a MOTChallenge sequence or folder of sequences, or a PointRCNN root.

#include <string>
#include <vector>

#include "cort/tracker/class_names.hpp"
#include "cort/io/sequence.hpp"

namespace cort::app {

enum class InputFormat { Auto, Kitti, Mot, PointRcnn };

InputFormat parseInputFormat(const std::string& name);  // "auto" | "kitti" | "mot" | "pointrcnn"
const char* toString(InputFormat format);

struct SequenceInput {
  std::string name;
  InputFormat format = InputFormat::Kitti;
  std::string path;        // the detection file (KITTI, MOT) or the PointRCNN root
  std::string seqinfo;     // MOT seqinfo.ini, when present
  std::string embeddings;  // embeddings CSV, or empty for IoU-only
};

// Throws std::runtime_error naming the path when nothing trackable is found or a requested
// sequence does not exist. `embeddings` is a CSV for a single sequence, or a folder holding
// <sequence>.csv for each. `notes` receives the folders that were skipped and why.
std::vector<SequenceInput> discoverSequences(const std::string& path, InputFormat format,
                                             const std::vector<std::string>& only,
                                             const std::string& embeddings,
                                             std::vector<std::string>& notes);

// Throws io::ParseError for malformed files.
io::DetectionSequence loadSequence(const SequenceInput& input, const ClassNames& classes);

}  // namespace cort::app
