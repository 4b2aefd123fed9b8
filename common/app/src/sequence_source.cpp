#include "cort/app/sequence_source.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "cort/io/formats.hpp"

namespace fs = std::filesystem;

namespace cort::app {

namespace {

const char* const kPointRcnnClasses[] = {"Pedestrian", "Car", "Cyclist"};

bool isPointRcnnRoot(const fs::path& dir) {
  return std::any_of(std::begin(kPointRcnnClasses), std::end(kPointRcnnClasses),
                     [&](const char* c) { return fs::is_directory(dir / c); });
}

bool isMotSequence(const fs::path& dir) { return fs::is_regular_file(dir / "det" / "det.txt"); }

// First non-blank line: KITTI rows are space separated with a type name in column 3, MOT rows
// are comma separated.
InputFormat sniffFile(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  while (std::getline(in, line)) {
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    return line.find(',') != std::string::npos ? InputFormat::Mot : InputFormat::Kitti;
  }
  return InputFormat::Kitti;
}

SequenceInput motSequence(const fs::path& dir) {
  SequenceInput s;
  s.name = dir.filename().string();
  s.format = InputFormat::Mot;
  s.path = (dir / "det" / "det.txt").string();
  if (fs::is_regular_file(dir / "seqinfo.ini")) s.seqinfo = (dir / "seqinfo.ini").string();
  return s;
}

std::vector<fs::path> sortedEntries(const fs::path& dir) {
  std::vector<fs::path> entries;
  for (const auto& e : fs::directory_iterator(dir)) entries.push_back(e.path());
  std::sort(entries.begin(), entries.end());
  return entries;
}

std::vector<SequenceInput> discover(const fs::path& path, InputFormat format, std::vector<std::string>& notes) {
  std::vector<SequenceInput> found;
  if (fs::is_regular_file(path)) {
    const bool mot_layout = path.filename() == "det.txt" && path.parent_path().filename() == "det";
    if (format == InputFormat::Auto) format = mot_layout ? InputFormat::Mot : sniffFile(path);
    if (format == InputFormat::PointRcnn) {
      // <root>/<Class>/<seq>.txt: the sequence is every class file of that name.
      found.push_back({path.stem().string(), format, path.parent_path().parent_path().string(), "", ""});
    } else if (format == InputFormat::Mot && mot_layout) {
      found.push_back(motSequence(path.parent_path().parent_path()));
    } else {
      // A file called detections.txt (as cort-synth writes) is named after its folder.
      const bool generic = path.stem() == "detections" && path.has_parent_path();
      found.push_back({generic ? path.parent_path().filename().string() : path.stem().string(), format,
                       path.string(), "", ""});
    }
    return found;
  }
  if (!fs::is_directory(path)) throw std::runtime_error(path.string() + ": no such file or folder");

  if ((format == InputFormat::Auto || format == InputFormat::PointRcnn) && isPointRcnnRoot(path)) {
    for (const auto& seq : io::listPointRcnnSequences(path.string())) {
      found.push_back({seq, InputFormat::PointRcnn, path.string(), "", ""});
    }
    return found;
  }
  if ((format == InputFormat::Auto || format == InputFormat::Mot) && isMotSequence(path)) {
    found.push_back(motSequence(path));
    return found;
  }
  for (const auto& entry : sortedEntries(path)) {
    if (fs::is_directory(entry) && (format == InputFormat::Auto || format == InputFormat::Mot)) {
      if (isMotSequence(entry)) {
        found.push_back(motSequence(entry));
      } else if (fs::is_regular_file(entry / "seqinfo.ini")) {
        notes.push_back("skipping " + entry.string() + ": no det/det.txt");
      }
    } else if (fs::is_regular_file(entry) && entry.extension() == ".txt" &&
               (format == InputFormat::Auto || format == InputFormat::Kitti)) {
      found.push_back({entry.stem().string(), InputFormat::Kitti, entry.string(), "", ""});
    }
  }
  return found;
}

}  // namespace

InputFormat parseInputFormat(const std::string& name) {
  if (name == "auto") return InputFormat::Auto;
  if (name == "kitti") return InputFormat::Kitti;
  if (name == "mot") return InputFormat::Mot;
  if (name == "pointrcnn") return InputFormat::PointRcnn;
  throw std::invalid_argument("unknown input format '" + name + "' (auto, kitti, mot, pointrcnn)");
}

const char* toString(InputFormat format) {
  switch (format) {
    case InputFormat::Auto: return "auto";
    case InputFormat::Kitti: return "kitti";
    case InputFormat::Mot: return "mot";
    case InputFormat::PointRcnn: return "pointrcnn";
  }
  return "?";
}

std::vector<SequenceInput> discoverSequences(const std::string& path, InputFormat format,
                                             const std::vector<std::string>& only,
                                             const std::string& embeddings,
                                             std::vector<std::string>& notes) {
  std::vector<SequenceInput> found;
  try {
    found = discover(fs::path(path), format, notes);
  } catch (const fs::filesystem_error& e) {
    throw std::runtime_error(path + ": " + e.code().message());
  }
  if (!only.empty()) {
    std::vector<SequenceInput> chosen;
    for (const auto& name : only) {
      const auto it = std::find_if(found.begin(), found.end(), [&](const SequenceInput& s) { return s.name == name; });
      if (it == found.end()) throw std::runtime_error(path + ": no sequence named '" + name + "'");
      chosen.push_back(*it);
    }
    found = std::move(chosen);
  }
  if (found.empty()) throw std::runtime_error(path + ": no detection sequences found (see --help for layouts)");

  if (!embeddings.empty()) {
    if (fs::is_directory(embeddings)) {
      for (auto& s : found) {
        const fs::path csv = fs::path(embeddings) / (s.name + ".csv");
        if (!fs::is_regular_file(csv)) throw std::runtime_error(csv.string() + ": embeddings file missing for sequence " + s.name);
        s.embeddings = csv.string();
      }
    } else if (found.size() == 1) {
      if (!fs::is_regular_file(embeddings)) throw std::runtime_error(embeddings + ": no such embeddings file");
      found.front().embeddings = embeddings;
    } else {
      throw std::runtime_error("--embeddings must be a folder of <sequence>.csv files when the input holds " +
                               std::to_string(found.size()) + " sequences");
    }
  }
  return found;
}

io::DetectionSequence loadSequence(const SequenceInput& input, const ClassNames& classes) {
  io::DetectionSequence seq;
  switch (input.format) {
    case InputFormat::Mot: {
      std::int64_t frames = 0;
      if (!input.seqinfo.empty()) frames = io::readSeqInfo(input.seqinfo).length;
      // MOT detections carry no class: they are the first configured class (the mot preset
      // has exactly one, "pedestrian").
      seq = io::readMotDetections(input.path, 0, frames);
      break;
    }
    case InputFormat::PointRcnn: seq = io::readPointRcnnSequence(input.path, input.name, classes); break;
    case InputFormat::Kitti:
    case InputFormat::Auto: seq = io::readKittiDetections(input.path, classes); break;
  }
  seq.name = input.name;
  if (!input.embeddings.empty()) io::readEmbeddings(input.embeddings, seq);
  return seq;
}

}  // namespace cort::app
