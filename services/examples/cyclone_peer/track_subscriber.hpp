#pragma once
// TrackSubscriber: reads cort/tracks (cort::msg::TrackFrame) with Cyclone DDS and writes the
// tracks of one stream's run as a KITTI tracking result file, row for row what cort-track writes
// for the same input and configuration.

#include <atomic>
#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

#include "cort.h"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/track_report.hpp"
#include "cyclone_entity.hpp"

namespace cort::cyclone_peer {

struct TrackSubscriberOptions {
  int domain = 0;
  std::string output;                // the KITTI result file
  std::vector<std::string> classes;  // the name of class_id 0, 1, ... (the tracker's classes)
  std::string stream;                // the stream to record; empty: the first one that arrives
  std::uint64_t frames = 0;          // stop after this many frames; 0: at the end of the run
  double idle_timeout_s = 0.0;       // stop this long after the last frame (once one came); 0: never
};

struct TrackSubscriberSummary {
  std::string stream;
  std::uint64_t frames = 0;               // TrackFrames of the recorded stream and run
  std::uint64_t rows = 0;                 // rows written
  std::uint64_t other_stream_frames = 0;  // TrackFrames of other streams, ignored
  bool end_of_stream = false;             // the run's end_of_stream message arrived
  std::uint32_t lost = 0;                 // samples Cyclone reports lost before they reached the reader
};

class TrackSubscriber {
 public:
  // Joins the domain, creates the reader and opens the output (std::runtime_error on failure).
  explicit TrackSubscriber(TrackSubscriberOptions options);

  // Records until stop(), options.frames frames, the run's end (TrackFrame.end_of_stream, or a
  // message of a later run: a result file holds one sequence) or the idle timeout; then closes
  // the file. Throws std::runtime_error naming topic, stream, frame and field for a track it
  // cannot write (a class id outside the class names).
  void run();
  // Async-signal-safe: run() returns within 100 ms.
  void stop() { stop_ = true; }

  const TrackSubscriberSummary& summary() const { return summary_; }

 private:
  // Prints the number of matched cort/tracks writers when it changed.
  void reportMatches();
  // Writes one frame's rows; false once the recording is complete.
  bool record(const cort_msg_TrackFrame& frame);

  TrackSubscriberOptions options_;
  ClassNames classes_;
  Entity participant_;
  Entity topic_;
  Entity reader_;
  Entity waitset_;
  std::ofstream out_;
  std::vector<TrackReport> rows_;  // reused for every frame
  std::uint32_t matched_writers_ = 0;
  bool started_ = false;
  std::uint32_t run_ = 0;
  std::int64_t last_frame_ = 0;
  TrackSubscriberSummary summary_;
  std::atomic<bool> stop_{false};
};

}  // namespace cort::cyclone_peer
