// MOTChallenge files: seqinfo.ini, det.txt, gt.txt and tracker results.

#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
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

// Columns shared by every MOT file (1-based in the docs, 0-based here).
constexpr std::size_t kFrameColumn = 0;
constexpr std::size_t kIdColumn = 1;
constexpr std::size_t kBoxColumn = 2;  // x, y, w, h
constexpr std::size_t kScoreColumn = 6;
constexpr std::size_t kClassColumn = 7;
constexpr std::size_t kVisibilityColumn = 8;
constexpr std::size_t kMaxColumns = 10;

// MOT boxes are (x, y, w, h): a negative extent is written explicitly, so it is always an error.
Box xywhBox(const Row& row) {
  const double x = row.coordinate(kBoxColumn, "x");
  const double y = row.coordinate(kBoxColumn + 1, "y");
  const double w = row.finite(kBoxColumn + 2, "w");
  const double h = row.finite(kBoxColumn + 3, "h");
  if (w < 0.0) {
    row.failColumn(kBoxColumn + 2, "w",
                   "negative box width " + std::string(row.field(kBoxColumn + 2)));
  }
  if (h < 0.0) {
    row.failColumn(kBoxColumn + 3, "h",
                   "negative box height " + std::string(row.field(kBoxColumn + 3)));
  }
  const Box box = Box::fromXywh(x, y, w, h);
  // The far corner is a coordinate too (the core's rule, box_check.hpp): finite x and w can add
  // up to infinity (1e308 + 1e308), or to a corner beyond the bound.
  if (const auto problem = coordinateProblem(box.x2))
    row.failColumn(kBoxColumn + 2, "w", "x + w " + *problem);
  if (const auto problem = coordinateProblem(box.y2))
    row.failColumn(kBoxColumn + 3, "h", "y + h " + *problem);
  return box;
}

// Columns a reader does not keep are still checked to be numbers: a shifted or garbled row
// should not pass just because its tail is ignored.
void checkIgnoredColumns(const Row& row, std::size_t first_column) {
  static const char* const kNames[kMaxColumns] = {"frame", "id",      "x",       "y",      "w", "h",
                                                  "score", "world x", "world y", "world z"};
  for (std::size_t column = first_column; column < row.size(); ++column) {
    row.number(column, kNames[column]);
  }
}

// seqinfo.ini keys CORT reads, in SeqInfo order.
enum SeqInfoKey : std::size_t { kName, kFrameRate, kSeqLength, kImWidth, kImHeight, kKeyCount };
constexpr const char* kSeqInfoKeys[kKeyCount] = {"name", "frameRate", "seqLength", "imWidth",
                                                 "imHeight"};

void storeSeqInfoValue(const std::string& path, std::size_t line, SeqInfoKey key,
                       std::string_view value, SeqInfo& info) {
  auto fail = [&](const std::string& expected) {
    throw ParseError(
        path, line,
        std::string(kSeqInfoKeys[key]) + ": " + text::quoted(value) + " is not " + expected);
  };
  switch (key) {
    case kName:
      info.name = std::string(value);
      return;
    case kFrameRate:
      if (text::parseNumber(value, info.frame_rate) != text::NumberStatus::kOk ||
          !std::isfinite(info.frame_rate) || info.frame_rate <= 0.0) {
        fail("a positive frame rate");
      }
      return;
    case kSeqLength:
      if (text::parseNumber(value, info.length) != text::NumberStatus::kOk || info.length < 0 ||
          info.length > kMaxFrames) {
        fail("a frame count in 0.." + std::to_string(kMaxFrames));
      }
      return;
    case kImWidth:
    case kImHeight: {
      int& size = key == kImWidth ? info.width : info.height;
      if (text::parseNumber(value, size) != text::NumberStatus::kOk || size < 0) {
        fail("a non-negative integer");
      }
      return;
    }
    case kKeyCount:
      return;
  }
}

}  // namespace

SeqInfo readSeqInfo(const std::string& path) {
  SeqInfo info;
  std::size_t key_lines[kKeyCount] = {};  // where each key was seen, 0 = not yet
  bool seen_sequence_section = false;
  bool in_sequence_section = false;
  text::forEachLine(path, [&](std::string_view line, std::size_t line_number) {
    if (line.front() == ';' || line.front() == '#') return;  // INI comments
    if (line.front() == '[') {
      if (line.back() != ']') throw ParseError(path, line_number, "unterminated section header");
      in_sequence_section =
          text::equalsIgnoreCase(text::trim(line.substr(1, line.size() - 2)), "Sequence");
      seen_sequence_section = seen_sequence_section || in_sequence_section;
      return;
    }
    const std::size_t equals = line.find('=');
    if (equals == std::string_view::npos) {
      throw ParseError(path, line_number, "expected key=value, found " + text::quoted(line));
    }
    if (!in_sequence_section) return;
    const std::string_view key = text::trim(line.substr(0, equals));
    for (std::size_t k = 0; k < kKeyCount; ++k) {
      if (!text::equalsIgnoreCase(key, kSeqInfoKeys[k])) continue;
      if (key_lines[k] != 0) {
        throw ParseError(path, line_number,
                         "duplicate key '" + std::string(kSeqInfoKeys[k]) + "' (first on line " +
                             std::to_string(key_lines[k]) + ")");
      }
      key_lines[k] = line_number;
      storeSeqInfoValue(path, line_number, static_cast<SeqInfoKey>(k),
                        text::trim(line.substr(equals + 1)), info);
    }
  });
  if (!seen_sequence_section) throw ParseError(path, 0, "no [Sequence] section");
  if (key_lines[kSeqLength] == 0) {
    throw ParseError(path, 0, "missing key 'seqLength' in [Sequence]");
  }
  return info;
}

namespace rows {

void motDetection(const text::Row& row, ClassId class_id, text::FrameSink& sink) {
  row.expectColumns(7, kMaxColumns);
  const std::int64_t frame_number = row.integer(kFrameColumn, "frame");
  row.integer(kIdColumn, "id");
  Detection detection;
  detection.class_id = class_id;
  detection.box = xywhBox(row);
  detection.score = row.finiteFloat(kScoreColumn, "conf");
  checkIgnoredColumns(row, kScoreColumn + 1);
  sink.frame(row, kFrameColumn, frame_number).detections.push_back(detection);
}

}  // namespace rows

DetectionSequence readMotDetections(const std::string& path, ClassId class_id,
                                    std::int64_t num_frames) {
  text::SequenceBuilder builder(path, "", 1, num_frames);
  text::forEachRow(path, Separator::kComma, [&](const Row& row) { rows::motDetection(row, class_id, builder); });
  return builder.finish();
}

std::vector<TrackedBox> readMotTracks(const std::string& path) {
  const text::TextFile file(path);
  std::vector<TrackedBox> rows;
  rows.reserve(file.lineCount());
  file.forEachRow(Separator::kComma, [&](const Row& row) {
    row.expectColumns(6, kMaxColumns);
    TrackedBox tracked;
    tracked.frame = row.integer(kFrameColumn, "frame");
    if (tracked.frame < 1) {
      row.failColumn(kFrameColumn, "frame",
                     "frame " + std::to_string(tracked.frame) +
                         " is before the first frame 1 (frames are 1-based)");
    }
    text::checkFrameLimit(row, kFrameColumn, tracked.frame, 1);
    tracked.id = row.integer(kIdColumn, "id");
    tracked.box = xywhBox(row);
    if (row.size() > kScoreColumn) tracked.score = row.finite(kScoreColumn, "score");
    // Only the MOT16+ gt layout (8 or 9 columns) has class and visibility; 10 columns is the
    // MOT15 / results layout with world coordinates there (see formats.hpp).
    if (row.size() == 8 || row.size() == 9) {
      const std::int64_t mot_class = row.integer(kClassColumn, "class");
      if (mot_class < std::numeric_limits<int>::min() ||
          mot_class > std::numeric_limits<int>::max()) {
        row.failColumn(kClassColumn, "class",
                       text::quoted(row.field(kClassColumn)) + " is out of range");
      }
      tracked.mot_class = static_cast<int>(mot_class);
      if (row.size() == 9) tracked.visibility = row.finite(kVisibilityColumn, "visibility");
    } else {
      checkIgnoredColumns(row, kScoreColumn + 1);
    }
    rows.push_back(std::move(tracked));
  });
  return rows;
}

void writeMotDetections(std::ostream& out, const DetectionSequence& sequence) {
  text::LineWriter writer(out);
  for (const Frame& frame : sequence.frames) {
    for (const Detection& detection : frame.detections) {
      const Box& b = detection.box;
      writer.print("%lld,-1,%.3f,%.3f,%.3f,%.3f,%.6f,-1,-1,-1\n",
                   static_cast<long long>(frame.number), b.x1, b.y1, b.width(), b.height(),
                   static_cast<double>(detection.score));
    }
  }
  writer.flush();
}

void writeMotTracks(std::ostream& out, const std::vector<TrackedBox>& rows) {
  text::LineWriter writer(out);
  for (const TrackedBox& row : rows) {
    const Box& b = row.box;
    writer.print("%lld,%lld,%.3f,%.3f,%.3f,%.3f,%.6f,%d,%.6f\n", static_cast<long long>(row.frame),
                 static_cast<long long>(row.id), b.x1, b.y1, b.width(), b.height(), row.score,
                 row.mot_class, row.visibility);
  }
  writer.flush();
}

void writeMotResults(std::ostream& out, std::int64_t frame,
                     const std::vector<TrackReport>& tracks) {
  text::LineWriter writer(out);
  for (const TrackReport& track : tracks) {
    const Box& b = track.box;
    writer.print("%lld,%llu,%.3f,%.3f,%.3f,%.3f,%.4f,-1,-1,-1\n", static_cast<long long>(frame),
                 static_cast<unsigned long long>(track.id), b.x1, b.y1, b.width(), b.height(),
                 static_cast<double>(track.score));
  }
  writer.flush();
}

}  // namespace cort::io
