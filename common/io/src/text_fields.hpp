#pragma once
// Internal to cort_io: the file reading, line splitting and strict number parsing that every
// reader shares, so that each format's reader only states its columns and its checks.
//
// Numbers go through std::from_chars: unlike strtod it ignores LC_NUMERIC (a German locale would
// make strtod stop at the '.'), does not allocate, and reports where it stopped, so a field with
// trailing garbage ("12a") is rejected by requiring the whole field to be consumed.

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdarg>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <string_view>
#include <system_error>
#include <utility>
#include <vector>

#include "cort/geometry/box.hpp"
#include "cort/geometry/box_check.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/detection.hpp"
#include "cort/io/formats.hpp"
#include "cort/io/sequence.hpp"

namespace cort::io::text {

inline bool isBlank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

inline bool equalsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

inline std::string_view trim(std::string_view s) {
  std::size_t begin = 0;
  std::size_t end = s.size();
  while (begin < end && isBlank(s[begin])) ++begin;
  while (end > begin && isBlank(s[end - 1])) --end;
  return s.substr(begin, end - begin);
}

// The whole file in one string: one read instead of a stream extraction per field keeps the big
// detection files fast. Every failure is a ParseError on the file as a whole (line 0).
inline std::string readFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (status.type() == fs::file_type::not_found) throw ParseError(path, 0, "file not found");
  if (status.type() == fs::file_type::directory) {
    throw ParseError(path, 0, "is a directory, not a file");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ParseError(path, 0, "cannot open file for reading");
  // Size the string once: growing it chunk by chunk copies a big file several times over.
  std::string contents;
  in.seekg(0, std::ios::end);
  const std::streamoff size = in.tellg();
  in.seekg(0, std::ios::beg);
  if (size > 0) {
    contents.resize(static_cast<std::size_t>(size));
    in.read(contents.data(), static_cast<std::streamsize>(size));
    contents.resize(static_cast<std::size_t>(in.gcount()));
  }
  in.clear();
  // Whatever the size did not cover: a file still growing, or one that cannot seek (a pipe).
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    contents.append(buffer, static_cast<std::size_t>(in.gcount()));
  }
  if (in.bad()) throw ParseError(path, 0, "read error");
  return contents;
}

enum class Separator {
  kComma,       // CSV: spaces around a field are tolerated, an empty field is an error
  kWhitespace,  // KITTI: any run of spaces and tabs
};

inline void splitFields(std::string_view line, Separator separator,
                        std::vector<std::string_view>& fields) {
  fields.clear();
  if (separator == Separator::kComma) {
    std::size_t begin = 0;
    while (true) {
      const std::size_t comma = line.find(',', begin);
      if (comma == std::string_view::npos) {
        fields.push_back(trim(line.substr(begin)));
        return;
      }
      fields.push_back(trim(line.substr(begin, comma - begin)));
      begin = comma + 1;
    }
  }
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && isBlank(line[i])) ++i;
    const std::size_t begin = i;
    while (i < line.size() && !isBlank(line[i])) ++i;
    if (i > begin) fields.push_back(line.substr(begin, i - begin));
  }
}

enum class NumberStatus { kOk, kEmpty, kInvalid, kOutOfRange };

// from_chars rejects an explicit plus sign; people do write "+1.5".
inline std::string_view withoutPlusSign(std::string_view text) {
  if (text.size() > 1 && text[0] == '+' && text[1] != '-' && text[1] != '+') text.remove_prefix(1);
  return text;
}

// The whole of `text` must be the number: "12a" is kInvalid, not 12.
template <typename Number>
NumberStatus parseNumber(std::string_view text, Number& value) {
  if (text.empty()) return NumberStatus::kEmpty;
  text = withoutPlusSign(text);
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (error == std::errc::result_out_of_range) return NumberStatus::kOutOfRange;
  if (error != std::errc() || end != text.data() + text.size()) return NumberStatus::kInvalid;
  return NumberStatus::kOk;
}

inline std::string quoted(std::string_view s) {
  // Long garbage (a binary file, a missing newline) would swamp the message: cut it.
  constexpr std::size_t kMaxShown = 40;
  std::string out = "'";
  out.append(s.substr(0, kMaxShown));
  if (s.size() > kMaxShown) out += "...";
  out += "'";
  return out;
}

// One non-blank line of a file split into fields, plus what an error message needs to point at
// it. Column numbers in messages are 1-based like the line numbers, matching the format docs.
class Row {
 public:
  Row(const std::string& path, std::size_t line, const std::vector<std::string_view>& fields,
      Separator separator)
      : path_(path), line_(line), fields_(fields), separator_(separator) {}

  std::size_t size() const { return fields_.size(); }
  std::string_view field(std::size_t column) const { return fields_[column]; }
  std::size_t line() const { return line_; }
  const std::string& path() const { return path_; }

  [[noreturn]] void fail(const std::string& message) const {
    throw ParseError(path_, line_, message);
  }
  [[noreturn]] void failColumn(std::size_t column, const char* name,
                               const std::string& message) const {
    fail("column " + std::to_string(column + 1) + " (" + name + "): " + message);
  }

  void expectColumns(std::size_t min_columns, std::size_t max_columns) const {
    if (size() >= min_columns && size() <= max_columns) return;
    std::string expected = std::to_string(min_columns);
    if (max_columns != min_columns) {
      expected += (max_columns == min_columns + 1 ? " or " : " to ") + std::to_string(max_columns);
    }
    const char* kind = separator_ == Separator::kComma ? "comma-separated" : "space-separated";
    fail("expected " + expected + " " + kind + " columns, found " + std::to_string(size()));
  }

  std::int64_t integer(std::size_t column, const char* name) const {
    std::int64_t value = 0;
    check(parseNumber(fields_[column], value), column, name, "an integer");
    return value;
  }

  // Any number, NaN and infinities included: for columns the reader validates but ignores.
  double number(std::size_t column, const char* name) const {
    double value = 0.0;
    check(parseNumber(fields_[column], value), column, name, "a number");
    return value;
  }

  double finite(std::size_t column, const char* name) const {
    const double value = number(column, name);
    if (!std::isfinite(value)) failColumn(column, name, quoted(field(column)) + " is not finite");
    return value;
  }

  // A box coordinate: finite and within the tracker's bound (cort/geometry/box_check.hpp), so a
  // finite 1e200 is refused here, at its line, rather than by the tracker later.
  double coordinate(std::size_t column, const char* name) const {
    const double value = finite(column, name);
    if (coordinateProblem(value))
      failColumn(column, name, quoted(field(column)) + " is outside " + coordinateRange() + " (box coordinates)");
    return value;
  }

  // A finite value that must also fit a float (scores, embeddings): 1e300 is not a confidence.
  float finiteFloat(std::size_t column, const char* name) const {
    const double value = finite(column, name);
    const float narrowed = static_cast<float>(value);
    if (!std::isfinite(narrowed)) {
      failColumn(column, name, quoted(field(column)) + " is out of range for a float");
    }
    return narrowed;
  }

 private:
  void check(NumberStatus status, std::size_t column, const char* name, const char* kind) const {
    switch (status) {
      case NumberStatus::kOk:
        return;
      case NumberStatus::kEmpty:
        failColumn(column, name, "empty field");
      case NumberStatus::kOutOfRange:
        failColumn(column, name, quoted(fields_[column]) + " is out of range");
      case NumberStatus::kInvalid:
        failColumn(column, name, quoted(fields_[column]) + " is not " + kind);
    }
  }

  const std::string& path_;
  std::size_t line_;
  const std::vector<std::string_view>& fields_;
  Separator separator_;
};

// A file read whole, iterated line by line. Lines end in "\n" or "\r\n"; a UTF-8 byte order mark
// (Windows editors add one) is skipped; blank lines are skipped and surrounding whitespace is
// removed, but line numbers stay physical.
class TextFile {
 public:
  explicit TextFile(const std::string& path) : path_(path), contents_(readFile(path)) {
    text_ = contents_;
    if (text_.substr(0, 3) == "\xEF\xBB\xBF") text_.remove_prefix(3);
  }

  // An upper bound on the number of rows, for reserving output space up front.
  std::size_t lineCount() const {
    return static_cast<std::size_t>(std::count(text_.begin(), text_.end(), '\n')) + 1;
  }

  // Calls on_line(std::string_view line, std::size_t line_number) for every non-blank line.
  template <typename OnLine>
  void forEachLine(OnLine&& on_line) const {
    std::size_t line_number = 0;
    std::size_t begin = 0;
    while (begin < text_.size()) {
      std::size_t end = text_.find('\n', begin);
      if (end == std::string_view::npos) end = text_.size();
      ++line_number;
      const std::string_view line = trim(text_.substr(begin, end - begin));
      begin = end + 1;
      if (!line.empty()) on_line(line, line_number);
    }
  }

  // Calls on_row(const Row&) for every non-blank line.
  template <typename OnRow>
  void forEachRow(Separator separator, OnRow&& on_row) const {
    std::vector<std::string_view> fields;
    forEachLine([&](std::string_view line, std::size_t line_number) {
      splitFields(line, separator, fields);
      const Row row(path_, line_number, fields, separator);
      on_row(row);
    });
  }

 private:
  std::string path_;
  std::string contents_;
  std::string_view text_;
};

// A file read a block at a time (64 kB, more for a longer line), line by line, for the streaming
// readers: the same lines, line numbers and file errors as TextFile, in memory bounded by the
// longest line plus one block.
class LineStream {
 public:
  explicit LineStream(const std::string& path) : path_(path) {
    namespace fs = std::filesystem;
    std::error_code error;
    const fs::file_status status = fs::status(path, error);
    if (status.type() == fs::file_type::not_found) throw ParseError(path, 0, "file not found");
    if (status.type() == fs::file_type::directory) throw ParseError(path, 0, "is a directory, not a file");
    in_.open(path, std::ios::binary);
    if (!in_) throw ParseError(path, 0, "cannot open file for reading");
  }

  const std::string& path() const { return path_; }

  // The next non-blank line, trimmed (valid until the next call), and its physical number; false
  // at the end of the file.
  bool next(std::string_view& line, std::size_t& line_number) {
    while (true) {
      // begin_ passes end_ by one after a last line without a newline.
      const std::size_t available = begin_ < end_ ? end_ - begin_ : 0;
      const char* const start = data_.get() + std::min(begin_, end_);
      const char* newline =
          available > 0 ? static_cast<const char*>(std::memchr(start, '\n', available)) : nullptr;
      if (newline == nullptr && !eof_) {
        fill();
        continue;
      }
      if (available == 0) return false;  // the end of the file, everything handed out
      const std::size_t stop = newline == nullptr ? end_ : static_cast<std::size_t>(newline - data_.get());
      std::string_view text(start, stop - begin_);
      if (line_number_ == 0 && text.substr(0, 3) == "\xEF\xBB\xBF") text.remove_prefix(3);
      ++line_number_;
      begin_ = stop + 1;
      text = trim(text);
      if (text.empty()) continue;
      line = text;
      line_number = line_number_;
      return true;
    }
  }

 private:
  // Moves the unread rest to the front (growing the buffer when one line fills it) and reads on.
  void fill() {
    const std::size_t rest = end_ - std::min(begin_, end_);
    if (rest > 0 && begin_ > 0) std::memmove(data_.get(), data_.get() + begin_, rest);
    begin_ = 0;
    end_ = rest;
    if (end_ == capacity_) {
      std::unique_ptr<char[]> bigger(new char[capacity_ * 2]);
      std::memcpy(bigger.get(), data_.get(), end_);
      data_ = std::move(bigger);
      capacity_ *= 2;
    }
    in_.read(data_.get() + end_, static_cast<std::streamsize>(capacity_ - end_));
    end_ += static_cast<std::size_t>(in_.gcount());
    if (in_.bad()) throw ParseError(path_, 0, "read error");
    eof_ = in_.eof() || in_.gcount() == 0;
  }

  std::string path_;
  std::ifstream in_;
  std::size_t capacity_ = 1 << 16;  // grows for a longer line
  std::unique_ptr<char[]> data_{new char[capacity_]};
  std::size_t begin_ = 0, end_ = 0;  // the unread bytes
  std::size_t line_number_ = 0;
  bool eof_ = false;
};

template <typename OnLine>
void forEachLine(const std::string& path, OnLine&& on_line) {
  TextFile(path).forEachLine(on_line);
}

template <typename OnRow>
void forEachRow(const std::string& path, Separator separator, OnRow&& on_row) {
  TextFile(path).forEachRow(separator, on_row);
}

// Corners read from four consecutive columns (KITTI, PointRCNN). Inverted corners (x2 < x1)
// mean a negative extent, which no detector produces; `allow_inverted` is for result files of
// other trackers, see readKittiTracks.
inline Box cornerBox(const Row& row, std::size_t first_column, bool allow_inverted = false) {
  const Box box{row.coordinate(first_column, "x1"), row.coordinate(first_column + 1, "y1"),
                row.coordinate(first_column + 2, "x2"), row.coordinate(first_column + 3, "y2")};
  if (!allow_inverted) {
    if (box.x2 < box.x1) {
      row.fail("negative box width: x2 " + std::string(row.field(first_column + 2)) + " < x1 " +
               std::string(row.field(first_column)));
    }
    if (box.y2 < box.y1) {
      row.fail("negative box height: y2 " + std::string(row.field(first_column + 3)) + " < y1 " +
               std::string(row.field(first_column + 1)));
    }
  }
  return box;
}

inline std::string knownClassList(const ClassNames& classes) {
  if (classes.empty()) return "none configured";
  std::string list;
  for (const std::string& name : classes.names()) {
    if (!list.empty()) list += ", ";
    list += name;
  }
  return list;
}

inline ClassId findClass(const Row& row, const ClassNames& classes, std::string_view name) {
  const std::optional<ClassId> id = classes.find(name);
  if (!id) {
    row.fail("unknown class " + quoted(name) + " (known: " + knownClassList(classes) + ")");
  }
  return *id;
}

// Frame `number` (from `column` of `row`, frames counted from `first_frame`) must be one of the
// first kMaxFrames: what no sequence exceeds, and what keeps frame arithmetic downstream
// (a length of last frame + 1) from overflowing.
inline void checkFrameLimit(const Row& row, std::size_t column, std::int64_t number, std::int64_t first_frame) {
  if (number - first_frame < kMaxFrames) return;
  row.failColumn(column, "frame",
                 "frame " + std::to_string(number) + " exceeds the supported maximum of " +
                     std::to_string(kMaxFrames) + " frames");
}

// Where a detection reader's rows go: the frame numbered `number` (from `column` of `row`), which
// the sink checks and creates. SequenceBuilder collects a whole file; FrameStream hands frames
// out one by one (detection_stream.hpp).
class FrameSink {
 public:
  virtual Frame& frame(const Row& row, std::size_t column, std::int64_t number) = 0;

 protected:
  ~FrameSink() = default;
};

// The checks every frame number of a detection file passes, whatever reads it: not before
// `first_frame`, not beyond `num_frames` (when > 0), within kMaxFrames.
inline void checkFrameNumber(const Row& row, std::size_t column, std::int64_t number, std::int64_t first_frame,
                             std::int64_t num_frames) {
  if (number < first_frame) {
    if (first_frame == 0) {
      row.failColumn(column, "frame", "frame " + std::to_string(number) + " is negative");
    }
    row.failColumn(column, "frame",
                   "frame " + std::to_string(number) + " is before the first frame " +
                       std::to_string(first_frame) + " (frames are " + std::to_string(first_frame) + "-based)");
  }
  const std::int64_t index = number - first_frame;
  if (num_frames > 0 && index >= num_frames) {
    row.failColumn(column, "frame",
                   "frame " + std::to_string(number) + " is beyond the sequence length of " +
                       std::to_string(num_frames) + " frames (last frame " +
                       std::to_string(first_frame + num_frames - 1) + ")");
  }
  if (index >= kMaxFrames) {
    row.failColumn(column, "frame",
                   "frame " + std::to_string(number) + " exceeds the supported maximum of " +
                       std::to_string(kMaxFrames) + " frames");
  }
}

// A sequence length given by the caller (seqinfo.ini): >= 0 and within kMaxFrames.
inline void checkSequenceLength(const std::string& path, std::int64_t num_frames) {
  if (num_frames < 0) {
    throw std::invalid_argument("num_frames must be >= 0, got " + std::to_string(num_frames));
  }
  if (num_frames > kMaxFrames) {
    throw ParseError(path, 0,
                     "sequence length " + std::to_string(num_frames) + " exceeds the supported maximum of " +
                         std::to_string(kMaxFrames) + " frames");
  }
}

// Collects detections into the consecutive frames a DetectionSequence promises, checking every
// frame number against the sequence bounds. Rows may come in any frame order; within a frame
// detections keep the order they were added in.
class SequenceBuilder final : public FrameSink {
 public:
  SequenceBuilder(const std::string& path, std::string name, std::int64_t first_frame,
                  std::int64_t num_frames)
      : first_frame_(first_frame), num_frames_(num_frames) {
    checkSequenceLength(path, num_frames);
    sequence_.name = std::move(name);
    sequence_.first_frame = first_frame;
    resize(num_frames);
  }

  // The frame numbered `number` (from `column` of `row`), created if needed.
  Frame& frame(const Row& row, std::size_t column, std::int64_t number) override {
    checkFrameNumber(row, column, number, first_frame_, num_frames_);
    const std::int64_t index = number - first_frame_;
    if (index >= static_cast<std::int64_t>(sequence_.frames.size())) resize(index + 1);
    return sequence_.frames[static_cast<std::size_t>(index)];
  }

  DetectionSequence finish() { return std::move(sequence_); }

 private:
  void resize(std::int64_t count) {
    const std::size_t old_size = sequence_.frames.size();
    sequence_.frames.resize(static_cast<std::size_t>(count));
    for (std::size_t i = old_size; i < sequence_.frames.size(); ++i) {
      sequence_.frames[i].number = first_frame_ + static_cast<std::int64_t>(i);
    }
  }

  std::int64_t first_frame_;
  std::int64_t num_frames_;
  DetectionSequence sequence_;
};

// Writers format each line with snprintf (deterministic, no stream state or locale facets
// involved) into a string that goes to the stream in large blocks. The owner calls flush() when
// done; there is no flush in the destructor, so a writer that throws half-way (a bad class id)
// does not do stream I/O while unwinding.
class LineWriter {
 public:
  explicit LineWriter(std::ostream& out) : out_(out) {}
  LineWriter(const LineWriter&) = delete;
  LineWriter& operator=(const LineWriter&) = delete;

  [[gnu::format(printf, 2, 3)]] void print(const char* format, ...) {
    va_list args;
    va_start(args, format);
    va_list retry;
    va_copy(retry, args);
    char line[512];
    const int length = std::vsnprintf(line, sizeof line, format, args);
    va_end(args);
    if (length >= 0 && static_cast<std::size_t>(length) < sizeof line) {
      buffer_.append(line, static_cast<std::size_t>(length));
    } else if (length >= 0) {
      // Only absurd values (a 1e300 coordinate printed with %f) get here.
      const std::size_t old_size = buffer_.size();
      buffer_.resize(old_size + static_cast<std::size_t>(length) + 1);
      std::vsnprintf(&buffer_[old_size], static_cast<std::size_t>(length) + 1, format, retry);
      buffer_.resize(old_size + static_cast<std::size_t>(length));
    }
    va_end(retry);
    if (buffer_.size() >= kFlushSize) flush();
  }

  void flush() {
    out_.write(buffer_.data(), static_cast<std::streamsize>(buffer_.size()));
    buffer_.clear();
  }

 private:
  static constexpr std::size_t kFlushSize = 1 << 16;
  std::ostream& out_;
  std::string buffer_;
};

}  // namespace cort::io::text
