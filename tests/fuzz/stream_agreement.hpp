#pragma once
// The streaming reader (cort/io/frame_streams.hpp) against the whole-file one on the same input:
// the same frames, or the same ParseError; the stream may refuse rows out of frame order
// (UnsortedInput), which the whole-file reader accepts. A difference is judged only once the
// stream has ended: a frame it gave before it found a row out of order (or a bad row) may lack
// rows that come later in the file, and that input is not streamed (sequence_stream.hpp).

#include <exception>
#include <optional>
#include <string>

#include "cort/io/frame_streams.hpp"
#include "expect.hpp"

namespace cort::fuzz {

// `whole` is the whole-file reader's sequence, or nullopt with its error in `whole_error`.
template <typename OpenStream>
void checkStreamAgrees(const std::optional<io::DetectionSequence>& whole, const std::string& whole_error,
                       OpenStream&& open_stream) {
  try {
    io::FrameStream stream = open_stream();
    Frame frame;
    std::size_t i = 0;
    const char* difference = nullptr;  // the first one
    const auto differs = [&](bool same, const char* what) {
      if (!same && difference == nullptr) difference = what;
      return !same;
    };
    while (stream.next(frame)) {
      if (!whole.has_value() || difference != nullptr) continue;
      if (differs(i < whole->frames.size(), "the stream gives no extra frame")) continue;
      const Frame& expected = whole->frames[i++];
      if (differs(frame.number == expected.number, "the stream's frame numbers")) continue;
      if (differs(frame.detections.size() == expected.detections.size(), "the stream's detection counts")) continue;
      for (std::size_t d = 0; d < frame.detections.size(); ++d) {
        const Detection &a = frame.detections[d], &b = expected.detections[d];
        differs(a.class_id == b.class_id && a.box == b.box && a.score == b.score, "the stream's detections");
      }
    }
    expect(whole.has_value(), "the stream accepts only what the whole-file reader accepts");
    expect(difference == nullptr, difference);
    expect(i == whole->frames.size(), "the stream gives every frame");
  } catch (const io::UnsortedInput&) {
  } catch (const io::ParseError& e) {
    expect(!whole.has_value() && whole_error == e.what(), "the stream's error is the whole-file reader's");
  }
}

}  // namespace cort::fuzz
