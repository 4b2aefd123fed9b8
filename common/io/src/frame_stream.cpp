// FrameStream: a detection file frame by frame (frame_streams.hpp).

#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cort/io/frame_streams.hpp"
#include "detection_rows.hpp"
#include "text_fields.hpp"

namespace cort::io {

// The frame being filled and, once a row of a later frame arrives, the one it completed: at most
// two frames in memory.
struct FrameStream::State final : text::FrameSink {
  using ParseRow = std::function<void(const text::Row&, text::FrameSink&)>;

  State(const std::string& path, text::Separator separator, std::int64_t first, std::int64_t length, ParseRow parse)
      : lines(path), separator(separator), first_frame(first), num_frames(length), parse_row(std::move(parse)),
        next_number(first) {
    text::checkSequenceLength(path, length);
  }

  Frame& frame(const text::Row& row, std::size_t column, std::int64_t number) override {
    text::checkFrameNumber(row, column, number, first_frame, num_frames);
    // Only the first row finds no current frame, and checkFrameNumber keeps it >= first_frame.
    if (current && number < current->number) {
      throw UnsortedInput(row.path(), row.line(),
                          "frame " + std::to_string(number) + " comes after frame " + std::to_string(current->number) +
                              ": the file is not sorted by frame");
    }
    if (current && number == current->number) return *current;
    if (current) completed = std::move(current);
    current.emplace();
    current->number = number;
    return *current;
  }

  text::LineStream lines;
  text::Separator separator;
  std::int64_t first_frame;
  std::int64_t num_frames;
  ParseRow parse_row;
  std::int64_t next_number;  // of the next frame next() returns
  std::optional<Frame> current, completed;
  bool end = false;
  std::vector<std::string_view> fields;
};

FrameStream::FrameStream(std::unique_ptr<State> state) : state_(std::move(state)) {}
FrameStream::FrameStream(FrameStream&&) noexcept = default;
FrameStream& FrameStream::operator=(FrameStream&&) noexcept = default;
FrameStream::~FrameStream() = default;

FrameStream FrameStream::kitti(const std::string& path, const ClassNames& classes, std::int64_t num_frames) {
  return FrameStream(std::make_unique<State>(
      path, text::Separator::kWhitespace, 0, num_frames,
      [classes](const text::Row& row, text::FrameSink& sink) { rows::kittiDetection(row, classes, sink); }));
}

FrameStream FrameStream::mot(const std::string& path, ClassId class_id, std::int64_t num_frames) {
  return FrameStream(std::make_unique<State>(
      path, text::Separator::kComma, 1, num_frames,
      [class_id](const text::Row& row, text::FrameSink& sink) { rows::motDetection(row, class_id, sink); }));
}

std::int64_t FrameStream::firstFrame() const { return state_->first_frame; }

bool FrameStream::next(Frame& frame) {
  State& s = *state_;
  const auto empty_frame = [&] {
    frame = Frame();
    frame.number = s.next_number++;
    return true;
  };
  while (true) {
    if (s.completed) {
      if (s.next_number < s.completed->number) return empty_frame();  // a frame without rows
      frame = std::move(*s.completed);
      s.completed.reset();
      ++s.next_number;
      return true;
    }
    if (s.end) {
      if (s.current) {
        s.completed = std::move(s.current);
        s.current.reset();
        continue;
      }
      if (s.num_frames > 0 && s.next_number < s.first_frame + s.num_frames) return empty_frame();
      return false;
    }
    std::string_view line;
    std::size_t line_number = 0;
    if (!s.lines.next(line, line_number)) {
      s.end = true;
      continue;
    }
    text::splitFields(line, s.separator, s.fields);
    const text::Row row(s.lines.path(), line_number, s.fields, s.separator);
    s.parse_row(row, s);
  }
}

}  // namespace cort::io
