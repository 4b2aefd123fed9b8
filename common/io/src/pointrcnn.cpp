// PointRCNN public detections for the KITTI dev split: one CSV per class folder and sequence.

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "cort/io/formats.hpp"
#include "text_fields.hpp"

namespace cort::io {

namespace {

namespace fs = std::filesystem;
using text::Row;
using text::Separator;

struct PointRcnnClass {
  const char* folder;  // also the class name looked up in ClassNames
  std::int64_t type_id;
};
// In type id order, which is also the order of detections within a frame.
constexpr PointRcnnClass kPointRcnnClasses[] = {{"Pedestrian", 1}, {"Car", 2}, {"Cyclist", 3}};

// frame,type,x1,y1,x2,y2,score,<7 or 8 3D fields>
constexpr std::size_t kFrameColumn = 0;
constexpr std::size_t kTypeColumn = 1;
constexpr std::size_t kBoxColumn = 2;
constexpr std::size_t kScoreColumn = 6;
constexpr std::size_t kFirst3dColumn = 7;
constexpr std::size_t kMinColumns = kFirst3dColumn + 7;
constexpr std::size_t kMaxColumns = kFirst3dColumn + 8;

std::string typeName(std::int64_t type_id) {
  for (const PointRcnnClass& c : kPointRcnnClasses) {
    if (c.type_id == type_id) return c.folder;
  }
  return "unknown";
}

// std::filesystem reports problems through error codes here; they become ParseErrors so that
// callers only ever handle one exception type for bad input.
bool isDirectory(const fs::path& path) {
  std::error_code error;
  return fs::is_directory(path, error);
}

bool fileExists(const fs::path& path) {
  std::error_code error;
  const bool exists = fs::exists(path, error);
  if (error) throw ParseError(path.string(), 0, "cannot access: " + error.message());
  return exists;
}

void readClassFile(const std::string& path, const PointRcnnClass& point_rcnn_class,
                   const ClassNames& classes, text::SequenceBuilder& builder) {
  // Looked up at the first row: an empty file of a class the configuration lacks is harmless.
  std::optional<ClassId> class_id;
  text::forEachRow(path, Separator::kComma, [&](const Row& row) {
    row.expectColumns(kMinColumns, kMaxColumns);
    const std::int64_t frame_number = row.integer(kFrameColumn, "frame");
    const std::int64_t type_id = row.integer(kTypeColumn, "type");
    if (type_id != point_rcnn_class.type_id) {
      row.failColumn(kTypeColumn, "type",
                     "type " + std::to_string(type_id) + " (" + typeName(type_id) +
                         ") does not match the folder " + point_rcnn_class.folder + " (type " +
                         std::to_string(point_rcnn_class.type_id) + ")");
    }
    if (!class_id) class_id = text::findClass(row, classes, point_rcnn_class.folder);
    Detection detection;
    detection.class_id = *class_id;
    detection.box = text::cornerBox(row, kBoxColumn);
    detection.score = pointRcnnScore(row.finite(kScoreColumn, "score"));
    for (std::size_t column = kFirst3dColumn; column < row.size(); ++column) {
      row.number(column, "3D field");
    }
    builder.frame(row, kFrameColumn, frame_number).detections.push_back(detection);
  });
}

}  // namespace

float pointRcnnScore(double logit) {
  // Two forms of the same function so that exp never overflows: exp(-logit) for large negative
  // logits would be inf, exp(logit) for large positive ones.
  if (logit >= 0.0) return static_cast<float>(1.0 / (1.0 + std::exp(-logit)));
  const double e = std::exp(logit);
  return static_cast<float>(e / (1.0 + e));
}

DetectionSequence readPointRcnnSequence(const std::string& root, const std::string& sequence,
                                        const ClassNames& classes, std::int64_t num_frames) {
  if (sequence.empty()) throw ParseError(root, 0, "empty PointRCNN sequence name");
  if (!isDirectory(root)) {
    throw ParseError(root, 0,
                     "PointRCNN root folder not found (reading sequence '" + sequence + "')");
  }
  text::SequenceBuilder builder(root, sequence, 0, num_frames);
  bool found_any = false;
  for (const PointRcnnClass& point_rcnn_class : kPointRcnnClasses) {
    const fs::path file = fs::path(root) / point_rcnn_class.folder / (sequence + ".txt");
    if (!fileExists(file)) continue;
    found_any = true;
    readClassFile(file.string(), point_rcnn_class, classes, builder);
  }
  if (!found_any) {
    throw ParseError(root, 0,
                     "no PointRCNN detections for sequence '" + sequence +
                         "' (none of Pedestrian/" + sequence + ".txt, Car/" + sequence +
                         ".txt, Cyclist/" + sequence + ".txt exists)");
  }
  return builder.finish();
}

std::vector<std::string> listPointRcnnSequences(const std::string& root) {
  if (!isDirectory(root)) throw ParseError(root, 0, "PointRCNN root folder not found");
  std::set<std::string> names;
  bool found_folder = false;
  for (const PointRcnnClass& point_rcnn_class : kPointRcnnClasses) {
    const fs::path folder = fs::path(root) / point_rcnn_class.folder;
    if (!isDirectory(folder)) continue;
    found_folder = true;
    std::error_code error;
    for (fs::directory_iterator it(folder, error), end; !error && it != end; it.increment(error)) {
      const fs::path& file = it->path();
      std::error_code type_error;
      if (file.extension() == ".txt" && it->is_regular_file(type_error)) {
        names.insert(file.stem().string());
      }
    }
    if (error) throw ParseError(folder.string(), 0, "cannot list folder: " + error.message());
  }
  if (!found_folder) {
    throw ParseError(root, 0, "no Pedestrian, Car or Cyclist folder: not a PointRCNN root");
  }
  return {names.begin(), names.end()};
}

}  // namespace cort::io
