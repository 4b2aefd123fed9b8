// CORT's embeddings CSV: one appearance vector per detection, attached to a DetectionSequence.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <unordered_map>
#include <vector>

#include "cort/io/formats.hpp"
#include "text_fields.hpp"

namespace cort::io {

namespace {

using text::Row;
using text::Separator;

constexpr std::size_t kFrameColumn = 0;
constexpr std::size_t kIndexColumn = 1;
constexpr std::size_t kFirstValueColumn = 2;

// The rows read so far for one frame. Values go straight to their final row-major place, so
// committing is a copy into the frame's matrix.
struct StagedFrame {
  std::size_t frame_index = 0;
  std::size_t first_line = 0;
  std::size_t covered = 0;
  std::vector<std::size_t> row_lines;  // per detection: line of its row, 0 = none yet
  std::vector<float> values;           // detections x dimension
};

// Maps a frame number to its position in the sequence. The DetectionSequence invariant makes
// this arithmetic; a sequence assembled by hand that breaks it still works, through a map.
class FrameLookup {
 public:
  explicit FrameLookup(const DetectionSequence& sequence) : sequence_(sequence) {
    const std::vector<Frame>& frames = sequence.frames;
    for (std::size_t i = 0; i < frames.size() && consecutive_; ++i) {
      consecutive_ = frames[i].number == sequence.first_frame + static_cast<std::int64_t>(i);
    }
    if (!consecutive_) {
      for (std::size_t i = 0; i < frames.size(); ++i) by_number_.emplace(frames[i].number, i);
    }
  }

  // Position of frame `number`, or frames.size() when it is not in the sequence.
  std::size_t find(std::int64_t number) const {
    const std::size_t missing = sequence_.frames.size();
    if (!consecutive_) {
      const auto it = by_number_.find(number);
      return it == by_number_.end() ? missing : it->second;
    }
    if (number < sequence_.first_frame) return missing;
    // Unsigned arithmetic: the difference cannot overflow, whatever first_frame is.
    const std::uint64_t offset =
        static_cast<std::uint64_t>(number) - static_cast<std::uint64_t>(sequence_.first_frame);
    return offset < missing ? static_cast<std::size_t>(offset) : missing;
  }

  std::string describe() const {
    const std::vector<Frame>& frames = sequence_.frames;
    if (frames.empty()) return "the sequence has no frames";
    return "the sequence has frames " + std::to_string(frames.front().number) + ".." +
           std::to_string(frames.back().number);
  }

 private:
  const DetectionSequence& sequence_;
  bool consecutive_ = true;
  std::unordered_map<std::int64_t, std::size_t> by_number_;
};

}  // namespace

void readEmbeddings(const std::string& path, DetectionSequence& sequence) {
  const FrameLookup lookup(sequence);
  constexpr std::size_t kNotStaged = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> staged_of_frame(sequence.frames.size(), kNotStaged);
  std::vector<StagedFrame> staged;  // in order of first appearance in the file
  std::size_t dimension = 0;
  std::size_t dimension_line = 0;

  text::forEachRow(path, Separator::kComma, [&](const Row& row) {
    if (row.size() <= kFirstValueColumn) {
      row.fail("expected frame,index,v0,... (at least 3 comma-separated columns), found " +
               std::to_string(row.size()));
    }
    const std::size_t row_dimension = row.size() - kFirstValueColumn;
    if (dimension == 0) {
      dimension = row_dimension;
      dimension_line = row.line();
    } else if (row_dimension != dimension) {
      row.fail("inconsistent dimension: " + std::to_string(row_dimension) + " values, but line " +
               std::to_string(dimension_line) + " has " + std::to_string(dimension));
    }

    const std::int64_t frame_number = row.integer(kFrameColumn, "frame");
    const std::size_t frame_index = lookup.find(frame_number);
    if (frame_index == sequence.frames.size()) {
      row.failColumn(kFrameColumn, "frame",
                     "frame " + std::to_string(frame_number) + " is not in the sequence (" +
                         lookup.describe() + ")");
    }
    const std::size_t detection_count = sequence.frames[frame_index].detections.size();
    const std::int64_t index = row.integer(kIndexColumn, "index");
    if (index < 0 || static_cast<std::uint64_t>(index) >= detection_count) {
      row.failColumn(kIndexColumn, "index",
                     "index " + std::to_string(index) + " is out of range: frame " +
                         std::to_string(frame_number) + " has " + std::to_string(detection_count) +
                         " detections");
    }
    const std::size_t detection = static_cast<std::size_t>(index);

    if (staged_of_frame[frame_index] == kNotStaged) {
      staged_of_frame[frame_index] = staged.size();
      StagedFrame& fresh = staged.emplace_back();
      fresh.frame_index = frame_index;
      fresh.first_line = row.line();
      fresh.row_lines.assign(detection_count, 0);
      fresh.values.resize(detection_count * dimension);
    }
    StagedFrame& frame = staged[staged_of_frame[frame_index]];
    if (frame.row_lines[detection] != 0) {
      row.fail("duplicate row for frame " + std::to_string(frame_number) + " index " +
               std::to_string(index) + " (first on line " +
               std::to_string(frame.row_lines[detection]) + ")");
    }
    frame.row_lines[detection] = row.line();
    ++frame.covered;
    float* values = frame.values.data() + detection * dimension;
    for (std::size_t d = 0; d < dimension; ++d) {
      values[d] = row.finiteFloat(kFirstValueColumn + d, "value");
    }
  });

  // Coverage can only be judged once the whole file is read; report the frame whose rows start
  // first, at its first row.
  for (const StagedFrame& frame : staged) {
    if (frame.covered == frame.row_lines.size()) continue;
    const std::size_t missing = static_cast<std::size_t>(
        std::find(frame.row_lines.begin(), frame.row_lines.end(), 0) - frame.row_lines.begin());
    throw ParseError(path, frame.first_line,
                     "frame " + std::to_string(sequence.frames[frame.frame_index].number) +
                         " is partly covered: rows for " + std::to_string(frame.covered) + " of " +
                         std::to_string(frame.row_lines.size()) + " detections (index " +
                         std::to_string(missing) +
                         " missing); a frame needs a row for every detection or none");
  }

  // Everything is valid: commit.
  for (Frame& frame : sequence.frames) frame.embeddings = EmbeddingMatrix();
  for (const StagedFrame& staged_frame : staged) {
    sequence.frames[staged_frame.frame_index].embeddings = Eigen::Map<const EmbeddingMatrix>(
        staged_frame.values.data(), static_cast<Eigen::Index>(staged_frame.row_lines.size()),
        static_cast<Eigen::Index>(dimension));
  }
}

void writeEmbeddings(std::ostream& out, const DetectionSequence& sequence) {
  text::LineWriter writer(out);
  for (const Frame& frame : sequence.frames) {
    if (!frame.hasEmbeddings()) continue;
    const EmbeddingMatrix& embeddings = frame.embeddings;
    for (Eigen::Index row = 0; row < embeddings.rows(); ++row) {
      writer.print("%lld,%lld", static_cast<long long>(frame.number), static_cast<long long>(row));
      for (Eigen::Index column = 0; column < embeddings.cols(); ++column) {
        writer.print(",%.6g", static_cast<double>(embeddings(row, column)));
      }
      writer.print("\n");
    }
  }
  writer.flush();
}

}  // namespace cort::io
