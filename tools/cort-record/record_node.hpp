#pragma once
// RecordNode: cort-record's process. Subscribes to cort/tracks and writes one result file per
// stream and run (app::ResultWriter), frames in arrival order: DDS delivers one writer's samples
// of an instance (a stream) in order, so nothing is held back. A gap in the frame numbers is
// written as a gap, and counted; an exactly repeated frame number is ignored and counted; a
// message that does not convert (or names a class its tracker's table does not have) is skipped
// and counted.
//
// It takes no configuration of its own: the rows are the tracks the tracker marked reported
// (Track.reported, its output policy), and KITTI class names come from the cort/tracker_config
// sample whose fingerprint the TrackFrame carries (TRANSIENT_LOCAL: a recorder that starts after
// the tracker still gets it). A KITTI frame whose configuration has not arrived waits for it,
// and the later frames of its stream wait behind it (arrival order is kept): at most
// kMaxUnconfigured frames over all streams (then the oldest is given up), and at exit at most
// kConfigurationGrace more; a frame given up is counted (`unconfigured`) and reported, never
// dropped silently. MOT rows name no class, so MOT frames never wait.
//
// Runs: a TrackFrame with end_of_stream true closes its stream's file (flushed) and forgets the
// stream; a new TrackFrame.run, or a frame number going back (a restarted tracker), starts a new
// file. The first file of stream S is OUT/S.txt, later ones OUT/S+2.txt, OUT/S+3.txt, ... (S
// made safe by app::resultFileName, which never leaves a '+', so these cannot be another
// stream's). Memory is bounded by the streams open at once: a closed file is released, the
// summary lists at most kMaxListedFiles files, and app::StreamRuns remembers how many files a
// bounded number of ended streams had.
//
// run() records until stop() (any thread), SIGINT/SIGTERM (cort::dds::shutdownRequested()),
// `count` messages, `expect_frames` frames or `idle_timeout_s` without a message, then closes
// the files.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <cstdio>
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
#include "cort/app/stream_runs.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/class_names.hpp"
#include "cortPubSubTypes.h"

namespace cort::tools {

struct RecordNodeOptions {
  std::string output;  // folder: OUT/<stream>.txt
  app::ResultFormat format = app::ResultFormat::Kitti;
  int domain = -1;
  std::string security;             // security profile directory; empty: CORT_SECURITY, else none
  std::uint64_t count = 0;          // stop after N messages; 0 = no limit
  std::uint64_t expect_frames = 0;  // stop once N frames are written; 0 = no limit
  double idle_timeout_s = 0.0;      // stop S seconds after the last message, once one came; 0 = never
  bool echo = false;                // print "stream frame ntracks total_us" per message on stdout
  bool latency = false;             // measure now - stamp_ns per message
  bool busy_poll = false;
  bool progress = true;             // the start-up line on the log
  std::ostream* log = nullptr;      // nullptr = std::cerr
};

// Why a result file was closed.
enum class FileEnd { EndOfStream, Restart, Exit };
const char* toString(FileEnd end);

// One result file: one run of one stream.
struct RecordedStream {
  std::string stream;  // the file's name: the stream's for its first file, "S+2", "S+3"... after
  std::uint64_t frames = 0, rows = 0, tracks = 0;
  std::string output;
  std::string source;  // the stream (TrackFrame.stream)
  std::uint32_t run = 0;  // TrackFrame.run of its first frame
  FileEnd closed = FileEnd::Exit;
  std::uint64_t gaps = 0, missing_frames = 0;
};

// A run of frame numbers missing from a file.
struct FrameGap {
  std::string stream;
  std::int64_t first = 0, last = 0;  // the first and last missing frame
  std::uint64_t size() const { return static_cast<std::uint64_t>(last) - static_cast<std::uint64_t>(first) + 1; }
};

struct RecordSummary {
  int domain = 0;
  std::uint64_t messages = 0;
  std::uint64_t frames = 0;          // frames written, over all streams
  std::uint64_t invalid = 0;         // skipped: did not convert, or an unknown class
  std::uint64_t unconfigured = 0;    // not written: their cort/tracker_config never came (KITTI)
  std::uint64_t configurations = 0;  // distinct tracker configurations received
  std::uint64_t repeated = 0;        // frames whose number came again in a row, ignored
  std::uint64_t tracks = 0;          // distinct track ids, summed over the files
  std::uint64_t gaps = 0;            // jumps in a file's frame numbers
  std::uint64_t missing_frames = 0;  // the frame numbers they skipped
  FrameGap largest_gap;              // meaningful when gaps > 0
  std::uint64_t closed_end_of_stream = 0;  // files closed by an end_of_stream TrackFrame
  std::uint64_t closed_restart = 0;        // by a new run or a frame number going back
  std::uint64_t closed_exit = 0;           // open when the recorder stopped
  std::uint64_t files_not_listed = 0;      // beyond kMaxListedFiles
  std::vector<RecordedStream> streams;     // one per file, in the order they were closed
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
  // Creates the output folder, the participant and the readers. Throws std::runtime_error when
  // they cannot be created.
  explicit RecordNode(RecordNodeOptions options);
  ~RecordNode();
  RecordNode(const RecordNode&) = delete;
  RecordNode& operator=(const RecordNode&) = delete;

  // Throws std::runtime_error when a result file cannot be written.
  void run();
  void stop() { stop_ = true; }
  const RecordSummary& summary() const { return summary_; }

  // The summary lists this many files; later ones are only counted (files_not_listed).
  static constexpr std::size_t kMaxListedFiles = 1024;
  // KITTI frames waiting for their configuration, over all streams: beyond, the oldest is given up.
  static constexpr std::size_t kMaxUnconfigured = 1024;
  // Configurations kept (by fingerprint); beyond, the oldest is forgotten.
  static constexpr std::size_t kMaxConfigurations = 64;
  // At exit, how long frames still waiting may wait for their configuration.
  static constexpr std::chrono::milliseconds kConfigurationGrace{1000};

 private:
  using TracksReader = dds::Reader<msg::TrackFrame, msg::TrackFramePubSubType>;
  using ConfigReader = dds::Reader<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>;
  // A stream's open file: one run.
  struct StreamFile {
    app::ResultFile* file = nullptr;
    std::string key;          // writer_'s name for it: its path
    std::string name;         // RecordedStream::stream
    std::uint32_t index = 0;  // the stream's files before this one
    std::uint32_t run = 0;
    std::int64_t last = 0;    // the last frame written (the first to come, before it is written)
    std::uint64_t gaps = 0, missing_frames = 0;
  };
  using Streams = std::map<std::string, StreamFile>;

  bool finished() const;
  void onMessage(const msg::TrackFrame& message, std::chrono::steady_clock::time_point now);

  // The configuration side (class names by fingerprint):
  // Takes the configurations received (waiting up to `timeout` for one), then records the
  // waiting frames that now have theirs.
  void takeConfigurations(std::chrono::milliseconds timeout = std::chrono::milliseconds(0));
  // The class table of the frame's configuration; null when it has not arrived (KITTI only) and
  // the frame has a row to name.
  const ClassNames* classesOf(const msg::TrackFrame& message) const;
  void await(const msg::TrackFrame& message);
  void unwait(const std::string& stream);  // one frame of `stream` waits no more
  void giveUp(const msg::TrackFrame& message, const std::string& when);

  // The file side:
  // A frame whose class names are known: converted, checked, and written or closing its file.
  void record(const msg::TrackFrame& message, const ClassNames& classes);
  // The file `message`'s frame goes to: the stream's open one, or a new one (no file open, a new
  // run, a frame number going back). nullptr for a frame number that came again (counted).
  StreamFile* fileFor(const msg::TrackFrame& message);
  // Writes record()'s tracks_ and reported_.
  void write(StreamFile& s, std::int64_t frame, const ClassNames& classes);
  // Closes and forgets the stream's file.
  void close(Streams::iterator stream, FileEnd why);
  void finish();

  RecordNodeOptions options_;
  std::ostream& log_;
  std::atomic<bool> stop_{false};
  app::ResultWriter writer_;
  dds::Participant participant_;
  std::unique_ptr<ConfigReader> configs_;
  std::unique_ptr<TracksReader> reader_;
  std::map<std::uint64_t, ClassNames> tables_;  // class names by configuration fingerprint
  std::deque<std::uint64_t> table_order_;       // fingerprints, oldest first (kMaxConfigurations)
  std::deque<msg::TrackFrame> unconfigured_;    // KITTI frames waiting for their configuration
  std::map<std::string, std::size_t> waiting_;  // per stream: how many of them
  std::set<std::uint64_t> given_up_;            // fingerprints whose frames were given up (reported once)
  const ClassNames no_classes_;                 // MOT rows, and frames without a row
  // The frame being recorded: its tracks and which are rows (Track.reported); reused.
  std::vector<TrackReport> tracks_;
  std::vector<bool> reported_;
  Streams streams_;       // open files, by stream
  app::StreamRuns runs_;  // how many files ended streams had
  app::LatencyHistogram latencies_;  // fixed memory however long the recording runs
  std::chrono::steady_clock::time_point first_arrival_, last_arrival_;
  RecordSummary summary_;
};

// The summary's lines (one per file unless `quiet`, then the totals, gaps, repeats, latency).
void printSummary(const RecordSummary& summary, bool quiet, std::FILE* out);
nlohmann::json toJson(const RecordSummary& summary);

}  // namespace cort::tools
