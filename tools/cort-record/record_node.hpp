#pragma once
// RecordNode: cort-record's process. Subscribes to cort/tracks and writes one result file per
// stream (app::ResultWriter), frames in frame order: a frame that arrives ahead of a missing one
// is held until the gap fills (or the run ends, or kMaxHeld frames wait); a repeated frame is
// ignored with a warning; a message that does not convert (or names a class the KITTI table does
// not have) is skipped and counted.
//
// It takes no configuration of its own: the rows are the tracks the tracker marked reported
// (Track.reported, its output policy), and KITTI class names come from the cort/tracker_config
// sample whose fingerprint the TrackFrame carries (TRANSIENT_LOCAL: a recorder that starts after
// the tracker still gets it). A KITTI frame whose configuration has not arrived waits for it:
// at most kMaxUnconfigured frames (then the oldest is given up), and at exit at most
// kConfigurationGrace more; a frame given up is counted (`unconfigured`) and reported, never
// dropped silently. MOT rows name no class, so MOT frames never wait.
//
// run() records until stop() (any thread), SIGINT/SIGTERM (cort::dds::shutdownRequested()),
// `count` messages, `expect_frames` distinct frames or `idle_timeout_s` without a message, then
// writes the held frames and closes the files.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <iosfwd>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "cort/app/latency_histogram.hpp"
#include "cort/app/result_writer.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cortPubSubTypes.h"

namespace cort::tools {

struct RecordNodeOptions {
  std::string output;  // folder: OUT/<stream>.txt
  app::ResultFormat format = app::ResultFormat::Kitti;
  int domain = -1;
  std::uint64_t count = 0;          // stop after N messages; 0 = no limit
  std::uint64_t expect_frames = 0;  // stop once N distinct frames arrived; 0 = no limit
  double idle_timeout_s = 0.0;      // stop S seconds after the last message, once one came; 0 = never
  bool echo = false;                // print "stream frame ntracks total_us" per message on stdout
  bool latency = false;             // measure now - stamp_ns per message
  bool busy_poll = false;
  bool progress = true;             // the start-up line on the log
  std::ostream* log = nullptr;      // nullptr = std::cerr
};

struct RecordedStream {
  std::string stream;
  std::uint64_t frames = 0, rows = 0, tracks = 0;
  std::string output;
};

struct RecordSummary {
  int domain = 0;
  std::uint64_t messages = 0;
  std::uint64_t frames = 0;    // distinct frames over all streams
  std::uint64_t invalid = 0;   // skipped: did not convert, or an unknown class
  std::uint64_t unconfigured = 0;    // not written: their cort/tracker_config never came (KITTI)
  std::uint64_t configurations = 0;  // distinct tracker configurations received
  std::uint64_t repeated = 0;  // frames that came again, ignored
  std::uint64_t tracks = 0;    // distinct track ids, summed over the streams
  std::vector<RecordedStream> streams;
  double arrival_span_s = 0.0;  // first to last message
  double arrival_fps = 0.0;     // the rate the pipeline sustained
  std::uint64_t dropped = 0;    // reader queue overflows
  std::uint64_t lost = 0;       // samples DDS reported lost before they reached the recorder
  bool latency_measured = false;
  double latency_p50_us = 0.0, latency_p99_us = 0.0, latency_max_us = 0.0, latency_mean_us = 0.0;
  std::uint64_t latency_count = 0;
};

class RecordNode {
 public:
  // Creates the output folder, the participant and the reader. Throws std::runtime_error when
  // they cannot be created.
  explicit RecordNode(RecordNodeOptions options);
  ~RecordNode();
  RecordNode(const RecordNode&) = delete;
  RecordNode& operator=(const RecordNode&) = delete;

  // Throws std::runtime_error when a result file cannot be written.
  void run();
  void stop() { stop_ = true; }
  const RecordSummary& summary() const { return summary_; }

  // More frames than this held for one stream: a frame is missing for good, write on.
  static constexpr std::size_t kMaxHeld = 4096;
  // KITTI frames waiting for their configuration, over all streams: beyond, the oldest is given up.
  static constexpr std::size_t kMaxUnconfigured = 1024;
  // Configurations kept (by fingerprint); beyond, the oldest is forgotten.
  static constexpr std::size_t kMaxConfigurations = 64;
  // At exit, how long frames still waiting may wait for their configuration.
  static constexpr std::chrono::milliseconds kConfigurationGrace{1000};

 private:
  using TracksReader = dds::Reader<msg::TrackFrame, msg::TrackFramePubSubType>;
  using ConfigReader = dds::Reader<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>;
  // One frame's tracks, which of them are rows (Track.reported) and its class names.
  struct FrameRows {
    std::vector<TrackReport> tracks;
    std::vector<bool> reported;
    std::shared_ptr<const ClassNames> classes;
  };
  // A stream's place in frame order.
  struct StreamOrder {
    app::ResultFile* file = nullptr;
    bool started = false;
    std::int64_t next = 0;                                  // the frame to write next
    std::map<std::int64_t, FrameRows> held;  // frames that arrived early (all their tracks)
  };

  bool finished() const;
  void onMessage(const msg::TrackFrame& message, std::chrono::steady_clock::time_point now);
  // The configuration side (class names by fingerprint):
  // Takes the configurations received (waiting up to `timeout` for one), then records the
  // waiting frames that now have theirs.
  void takeConfigurations(std::chrono::milliseconds timeout = std::chrono::milliseconds(0));
  // The class table of the frame's configuration; null when it has not arrived (KITTI only) and
  // the frame has a row to name.
  std::shared_ptr<const ClassNames> classesOf(const msg::TrackFrame& message) const;
  void await(const msg::TrackFrame& message);
  void unwait(const std::string& stream);  // one frame of `stream` waits no more
  void giveUp(const msg::TrackFrame& message, const std::string& when);
  // A frame whose class names are known: converted, checked and put in frame order.
  void record(const msg::TrackFrame& message, std::shared_ptr<const ClassNames> classes);
  void write(StreamOrder& s, std::int64_t frame, const FrameRows& rows);
  void drain(StreamOrder& s, bool all);
  void finish();

  RecordNodeOptions options_;
  std::ostream& log_;
  std::atomic<bool> stop_{false};
  app::ResultWriter writer_;
  dds::Participant participant_;
  std::unique_ptr<TracksReader> reader_;
  std::unique_ptr<ConfigReader> configs_;
  std::map<std::uint64_t, std::shared_ptr<const ClassNames>> tables_;  // class names by configuration fingerprint
  std::deque<std::uint64_t> table_order_;       // fingerprints, oldest first (kMaxConfigurations)
  std::deque<msg::TrackFrame> unconfigured_;    // KITTI frames waiting for their configuration
  std::map<std::string, std::size_t> waiting_;  // per stream: how many of them
  std::set<std::uint64_t> given_up_;            // fingerprints whose frames were given up (reported once)
  const std::shared_ptr<const ClassNames> no_classes_ = std::make_shared<const ClassNames>();  // MOT
  std::map<std::string, StreamOrder> streams_;
  app::LatencyHistogram latencies_;  // fixed memory however long the recording runs
  std::chrono::steady_clock::time_point first_arrival_, last_arrival_;
  RecordSummary summary_;
};

nlohmann::json toJson(const RecordSummary& summary);

}  // namespace cort::tools
