// KITTI tracking label_02 files: detections, ground truth and tracker results.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "cort/io/formats.hpp"
#include "detection_rows.hpp"
#include "text_fields.hpp"

namespace cort::io {

namespace {

using text::Row;
using text::Separator;

// frame id type truncated occluded alpha x1 y1 x2 y2 h w l x y z ry [score], 0-based here.
constexpr std::size_t kFrameColumn = 0;
constexpr std::size_t kIdColumn = 1;
constexpr std::size_t kTypeColumn = 2;
constexpr std::size_t kTruncatedColumn = 3;
constexpr std::size_t kOccludedColumn = 4;
constexpr std::size_t kAlphaColumn = 5;
constexpr std::size_t kBoxColumn = 6;  // x1 y1 x2 y2
constexpr std::size_t kFirst3dColumn = 10;
constexpr std::size_t kScoreColumn = 17;
constexpr std::size_t kMinColumns = 17;
constexpr std::size_t kMaxColumns = 18;

// Every KITTI row has the same shape whether the reader keeps a column or not; the ignored
// numeric columns are still checked so a garbled row does not pass because its tail is unused.
void checkShape(const Row& row) {
  row.expectColumns(kMinColumns, kMaxColumns);
  static const char* const k3dNames[] = {"h", "w", "l", "x", "y", "z", "ry"};
  row.number(kAlphaColumn, "alpha");
  for (std::size_t i = 0; i < 7; ++i) row.number(kFirst3dColumn + i, k3dNames[i]);
}

// The KITTI devkit reads truncation and occlusion as int(float(x)): result files write
// "-1.000000". Converting the same way keeps CORT's view of a file identical to the devkit's.
int level(const Row& row, std::size_t column, const char* name) {
  const double value = row.finite(column, name);
  if (std::fabs(value) > 1e9) {
    row.failColumn(column, name, text::quoted(row.field(column)) + " is out of range");
  }
  return static_cast<int>(value);  // truncates toward zero, like Python's int()
}

// Case-insensitive like the class lookup (the devkit lowercases every type).
bool isDontCare(std::string_view type) { return text::equalsIgnoreCase(type, "DontCare"); }

// A type is one whitespace-separated field; "traffic light" would shift every later column.
const char* kittiType(const std::string& type, const char* writer) {
  const bool has_blank =
      std::any_of(type.begin(), type.end(), [](char c) { return text::isBlank(c) || c == '\n'; });
  if (type.empty() || has_blank) {
    throw std::invalid_argument(std::string(writer) + ": type '" + type +
                                "' is empty or contains whitespace");
  }
  return type.c_str();
}

// The 3D fields h w l x y z ry, which CORT does not track, as KITTI writes them when unknown.
constexpr const char* kUnknownObjectTail = "-1 -1 -1 -1000 -1000 -1000 -10";

}  // namespace

namespace rows {

void kittiDetection(const text::Row& row, const ClassNames& classes, text::FrameSink& sink) {
  checkShape(row);
  const std::int64_t frame_number = row.integer(kFrameColumn, "frame");
  row.integer(kIdColumn, "id");
  row.number(kTruncatedColumn, "truncated");
  row.number(kOccludedColumn, "occluded");
  const Box box = text::cornerBox(row, kBoxColumn);
  const float score = row.size() > kScoreColumn ? row.finiteFloat(kScoreColumn, "score") : 1.0f;
  // The frame is created even for DontCare rows: the row proves the frame exists.
  Frame& frame = sink.frame(row, kFrameColumn, frame_number);
  const std::string_view type = row.field(kTypeColumn);
  if (isDontCare(type)) return;
  Detection detection;
  detection.class_id = text::findClass(row, classes, type);
  detection.box = box;
  detection.score = score;
  frame.detections.push_back(detection);
}

}  // namespace rows

DetectionSequence readKittiDetections(const std::string& path, const ClassNames& classes,
                                      std::int64_t num_frames) {
  text::SequenceBuilder builder(path, "", 0, num_frames);
  text::forEachRow(path, Separator::kWhitespace,
                   [&](const Row& row) { rows::kittiDetection(row, classes, builder); });
  return builder.finish();
}

std::vector<TrackedBox> readKittiTracks(const std::string& path) {
  const text::TextFile file(path);
  std::vector<TrackedBox> rows;
  rows.reserve(file.lineCount());
  file.forEachRow(Separator::kWhitespace, [&](const Row& row) {
    checkShape(row);
    TrackedBox tracked;
    tracked.frame = row.integer(kFrameColumn, "frame");
    if (tracked.frame < 0) {
      row.failColumn(kFrameColumn, "frame",
                     "frame " + std::to_string(tracked.frame) + " is negative");
    }
    text::checkFrameLimit(row, kFrameColumn, tracked.frame, 0);
    tracked.id = row.integer(kIdColumn, "id");
    tracked.type = std::string(row.field(kTypeColumn));
    tracked.truncated = level(row, kTruncatedColumn, "truncated");
    tracked.occluded = level(row, kOccludedColumn, "occluded");
    tracked.box = text::cornerBox(row, kBoxColumn, /*allow_inverted=*/true);
    if (row.size() > kScoreColumn) tracked.score = row.finite(kScoreColumn, "score");
    rows.push_back(std::move(tracked));
  });
  return rows;
}

void writeKittiDetections(std::ostream& out, const DetectionSequence& sequence,
                          const ClassNames& classes) {
  text::LineWriter writer(out);
  for (const Frame& frame : sequence.frames) {
    for (const Detection& detection : frame.detections) {
      const Box& b = detection.box;
      writer.print("%lld -1 %s -1 -1 -10 %.6f %.6f %.6f %.6f %s %.6f\n",
                   static_cast<long long>(frame.number),
                   kittiType(classes.name(detection.class_id), "writeKittiDetections"), b.x1, b.y1,
                   b.x2, b.y2, kUnknownObjectTail, static_cast<double>(detection.score));
    }
  }
  writer.flush();
}

void writeKittiTracks(std::ostream& out, const std::vector<TrackedBox>& rows) {
  text::LineWriter writer(out);
  for (const TrackedBox& row : rows) {
    const Box& b = row.box;
    writer.print("%lld %lld %s %d %d -10 %.6f %.6f %.6f %.6f %s %.6f\n",
                 static_cast<long long>(row.frame), static_cast<long long>(row.id),
                 kittiType(row.type, "writeKittiTracks"), row.truncated, row.occluded, b.x1, b.y1,
                 b.x2, b.y2, kUnknownObjectTail, row.score);
  }
  writer.flush();
}

void writeKittiResults(std::ostream& out, std::int64_t frame,
                       const std::vector<TrackReport>& tracks, const ClassNames& classes) {
  text::LineWriter writer(out);
  for (const TrackReport& track : tracks) {
    const Box& b = track.box;
    writer.print("%lld %llu %s -1 -1 -10 %.6f %.6f %.6f %.6f %s %.6f\n",
                 static_cast<long long>(frame), static_cast<unsigned long long>(track.id),
                 kittiType(classes.name(track.class_id), "writeKittiResults"), b.x1, b.y1, b.x2,
                 b.y2, kUnknownObjectTail, static_cast<double>(track.score));
  }
  writer.flush();
}

}  // namespace cort::io
