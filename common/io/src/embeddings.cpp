// CORT's embeddings CSV: one appearance vector per detection, attached to a DetectionSequence.

#include <algorithm>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <unordered_map>
#include <vector>

#include "cort/io/formats.hpp"
#include "cort/io/frame_streams.hpp"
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

std::string describeFrames(std::size_t count, std::int64_t first, std::int64_t last);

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
    if (frames.empty()) return describeFrames(0, 0, 0);
    return describeFrames(frames.size(), frames.front().number, frames.back().number);
  }

 private:
  const DetectionSequence& sequence_;
  bool consecutive_ = true;
  std::unordered_map<std::int64_t, std::size_t> by_number_;
};

// The checks of a row before its frame is known: at least 3 columns, the file's dimension.
void checkRowShape(const Row& row, std::size_t& dimension, std::size_t& dimension_line) {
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
}

[[noreturn]] void failNotInSequence(const Row& row, std::int64_t frame_number, const std::string& description) {
  row.failColumn(kFrameColumn, "frame",
                 "frame " + std::to_string(frame_number) + " is not in the sequence (" + description + ")");
}

std::string describeFrames(std::size_t count, std::int64_t first, std::int64_t last) {
  if (count == 0) return "the sequence has no frames";
  return "the sequence has frames " + std::to_string(first) + ".." + std::to_string(last);
}

// The row's detection index, checked against the frame's detection count.
std::size_t detectionIndex(const Row& row, std::int64_t frame_number, std::size_t detection_count) {
  const std::int64_t index = row.integer(kIndexColumn, "index");
  if (index < 0 || static_cast<std::uint64_t>(index) >= detection_count) {
    row.failColumn(kIndexColumn, "index",
                   "index " + std::to_string(index) + " is out of range: frame " + std::to_string(frame_number) +
                       " has " + std::to_string(detection_count) + " detections");
  }
  return static_cast<std::size_t>(index);
}

// Stores the row's values in `frame` (its detection's place), refusing a second row for it.
void stageRow(const Row& row, std::int64_t frame_number, std::size_t detection, std::size_t dimension,
              StagedFrame& frame) {
  if (frame.row_lines[detection] != 0) {
    row.fail("duplicate row for frame " + std::to_string(frame_number) + " index " + std::to_string(detection) +
             " (first on line " + std::to_string(frame.row_lines[detection]) + ")");
  }
  frame.row_lines[detection] = row.line();
  ++frame.covered;
  float* values = frame.values.data() + detection * dimension;
  for (std::size_t d = 0; d < dimension; ++d) {
    values[d] = row.finiteFloat(kFirstValueColumn + d, "value");
  }
}

// The error for a frame some but not all of whose detections have a row.
ParseError partlyCovered(const std::string& path, std::int64_t frame_number, const StagedFrame& frame) {
  const std::size_t missing = static_cast<std::size_t>(
      std::find(frame.row_lines.begin(), frame.row_lines.end(), 0) - frame.row_lines.begin());
  return ParseError(path, frame.first_line,
                    "frame " + std::to_string(frame_number) + " is partly covered: rows for " +
                        std::to_string(frame.covered) + " of " + std::to_string(frame.row_lines.size()) +
                        " detections (index " + std::to_string(missing) +
                        " missing); a frame needs a row for every detection or none");
}

}  // namespace

void readEmbeddings(const std::string& path, DetectionSequence& sequence) {
  const FrameLookup lookup(sequence);
  constexpr std::size_t kNotStaged = std::numeric_limits<std::size_t>::max();
  std::vector<std::size_t> staged_of_frame(sequence.frames.size(), kNotStaged);
  std::vector<StagedFrame> staged;  // in order of first appearance in the file
  std::size_t dimension = 0;
  std::size_t dimension_line = 0;

  text::forEachRow(path, Separator::kComma, [&](const Row& row) {
    checkRowShape(row, dimension, dimension_line);
    const std::int64_t frame_number = row.integer(kFrameColumn, "frame");
    const std::size_t frame_index = lookup.find(frame_number);
    if (frame_index == sequence.frames.size()) failNotInSequence(row, frame_number, lookup.describe());
    const std::size_t detection_count = sequence.frames[frame_index].detections.size();
    const std::size_t detection = detectionIndex(row, frame_number, detection_count);

    if (staged_of_frame[frame_index] == kNotStaged) {
      staged_of_frame[frame_index] = staged.size();
      StagedFrame& fresh = staged.emplace_back();
      fresh.frame_index = frame_index;
      fresh.first_line = row.line();
      fresh.row_lines.assign(detection_count, 0);
      fresh.values.resize(detection_count * dimension);
    }
    stageRow(row, frame_number, detection, dimension, staged[staged_of_frame[frame_index]]);
  });

  // Coverage can only be judged once the whole file is read; report the frame whose rows start
  // first, at its first row.
  for (const StagedFrame& frame : staged) {
    if (frame.covered == frame.row_lines.size()) continue;
    throw partlyCovered(path, sequence.frames[frame.frame_index].number, frame);
  }

  // Everything is valid: commit.
  for (Frame& frame : sequence.frames) frame.embeddings = EmbeddingMatrix();
  for (const StagedFrame& staged_frame : staged) {
    sequence.frames[staged_frame.frame_index].embeddings = Eigen::Map<const EmbeddingMatrix>(
        staged_frame.values.data(), static_cast<Eigen::Index>(staged_frame.row_lines.size()),
        static_cast<Eigen::Index>(dimension));
  }
}

// ---- EmbeddingStream --------------------------------------------------------------------------

struct EmbeddingStream::State {
  State(const std::string& file, std::int64_t first, std::int64_t count, bool deferred)
      : path(file), lines(file), first_frame(first), frame_count(count), deferred_coverage(deferred),
        last_attached(first - 1) {}

  // Reads the next row into `pending` and checks what can be checked before its frame comes:
  // shape, dimension, frame number in the sequence and not gone by. False at the end of the file.
  bool readPending() {
    std::string_view line;
    std::size_t line_number = 0;
    if (!lines.next(line, line_number)) return false;
    pending.assign(line.data(), line.size());
    pending_line = line_number;
    text::splitFields(pending, Separator::kComma, fields);
    const Row row(path, pending_line, fields, Separator::kComma);
    checkRowShape(row, dimension, dimension_line);
    pending_frame = row.integer(kFrameColumn, "frame");
    if (pending_frame < first_frame || pending_frame - first_frame >= frame_count) {
      failNotInSequence(row, pending_frame,
                        describeFrames(static_cast<std::size_t>(frame_count), first_frame,
                                       first_frame + frame_count - 1));
    }
    if (pending_frame < last_attached) {
      throw UnsortedInput(path, pending_line,
                          "frame " + std::to_string(pending_frame) + " comes after frame " +
                              std::to_string(last_attached) + ": the file is not sorted by frame");
    }
    has_pending = true;
    return true;
  }

  std::string path;
  text::LineStream lines;
  std::int64_t first_frame, frame_count;
  bool deferred_coverage;
  std::int64_t last_attached;
  std::size_t dimension = 0, dimension_line = 0;
  std::string pending;  // the next row, read but not yet attached
  std::size_t pending_line = 0;
  std::int64_t pending_frame = 0;
  bool has_pending = false;
  std::vector<std::string_view> fields;
  StagedFrame staged;
  std::optional<ParseError> coverage_error;  // the first, when deferred
};

EmbeddingStream::EmbeddingStream(const std::string& path, std::int64_t first_frame, std::int64_t frame_count,
                                 bool deferred_coverage)
    : state_(std::make_unique<State>(path, first_frame, frame_count, deferred_coverage)) {}
EmbeddingStream::EmbeddingStream(EmbeddingStream&&) noexcept = default;
EmbeddingStream& EmbeddingStream::operator=(EmbeddingStream&&) noexcept = default;
EmbeddingStream::~EmbeddingStream() = default;

void EmbeddingStream::attach(Frame& frame) {
  State& s = *state_;
  frame.embeddings = EmbeddingMatrix();
  s.last_attached = frame.number;
  StagedFrame& staged = s.staged;
  staged.covered = 0;
  staged.first_line = 0;
  const std::size_t detection_count = frame.detections.size();
  while (s.has_pending || s.readPending()) {
    if (s.pending_frame != frame.number) break;  // a later frame's row (readPending refuses earlier ones)
    text::splitFields(s.pending, Separator::kComma, s.fields);
    const Row row(s.path, s.pending_line, s.fields, Separator::kComma);
    const std::size_t detection = detectionIndex(row, frame.number, detection_count);
    if (staged.first_line == 0) {
      staged.first_line = row.line();
      staged.row_lines.assign(detection_count, 0);
      staged.values.assign(detection_count * s.dimension, 0.0f);
    }
    stageRow(row, frame.number, detection, s.dimension, staged);
    s.has_pending = false;
  }
  if (staged.first_line == 0) return;  // no rows: IoU-only
  if (staged.covered != detection_count) {
    ParseError error = partlyCovered(s.path, frame.number, staged);
    if (!s.deferred_coverage) throw error;
    if (!s.coverage_error) s.coverage_error = std::move(error);
    return;
  }
  frame.embeddings = Eigen::Map<const EmbeddingMatrix>(staged.values.data(), static_cast<Eigen::Index>(detection_count),
                                                       static_cast<Eigen::Index>(s.dimension));
}

void EmbeddingStream::finish() {
  State& s = *state_;
  // Every frame was attached, so any row left is beyond the last frame or goes back: readPending
  // throws for it.
  s.last_attached = s.first_frame + s.frame_count - 1;
  while (s.has_pending || s.readPending()) {
    // A row of a frame not attached yet: the caller stopped early; nothing to check against.
    s.has_pending = false;
  }
  if (s.coverage_error) throw *s.coverage_error;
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
