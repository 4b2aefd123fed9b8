#pragma once
// RecordNode: cort-record's process. Subscribes to cort/tracks and writes one result file per
// stream, run and tracker (app::ResultWriter), frames in arrival order: DDS delivers one writer's
// samples of an instance (a stream) in order, so nothing is held back. A gap in the frame numbers
// is written as a gap, and counted; an exactly repeated frame number is ignored and counted; a
// message that does not convert (or names a class its tracker's table does not have) is skipped
// and counted. What run() took in one go is flushed to the files before it waits again, so a
// SIGKILL loses only the frames still in flight (in DDS, or waiting for their configuration).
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
// file. So does another tracker (another DataWriter of cort/tracks: a tracker that was
// restarted, whose run numbers and track ids start again while its frame numbers go on): each
// tracker's frames of a stream go to their own file, so track ids never collide within a file.
// The first file of stream S is OUT/S.txt, later ones OUT/S+2.txt, OUT/S+3.txt, ... (S encoded
// by app::resultFileName: injective, never leaves a '+', so these cannot be another stream's).
// A stream whose file cannot be made (app::resultFileName refuses its name, or the file cannot
// be created) is not written, counted (`unrecordable`) and reported; the other streams keep
// recording.
//
// Memory is bounded by the files open at once (app::StreamLimits): at most limits.max_streams;
// a frame that would open one more is refused (counted, logged), and a file whose stream sent
// nothing for limits.idle_timeout_s (its tracker went without ending the run) is closed. A closed
// file is released, the summary lists at most kMaxListedFiles files, and app::StreamRuns
// remembers how many files a bounded number of ended streams had.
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
#include "cort/app/rate_limited_log.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/app/result_writer.hpp"
#include "cort/app/stream_runs.hpp"
#include "cort/dds/health.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/class_names.hpp"
#include "cortPubSubTypes.h"

namespace cort::tools {

struct RecordNodeOptions {
  std::string output;  // folder: OUT/<stream>.txt
  app::ResultFormat format = app::ResultFormat::Kitti;
  // cort/tracks, or cort/tracks/refined (cort-tracker --fixed-lag): the same type and QoS.
  std::string topic = "cort/tracks";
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
  double health_period_s = 1.0;     // seconds between cort/health samples (cort/dds health.hpp); 0: none
  // Files open at once, and when an idle one is closed: longer than cort-tracker's 10 s by
  // default, so that a live tracker's end of run comes first.
  app::StreamLimits limits = {app::StreamLimits::kDefaultMaxStreams, 30.0};
};

// Why a result file was closed: end_of_stream; a new run or a frame number going back from its
// tracker; nothing for limits.idle_timeout_s; the recorder stopped.
enum class FileEnd { EndOfStream, Restart, Idle, Exit };
const char* toString(FileEnd end);

// One result file: one run of one stream.
struct RecordedStream {
  std::string stream;  // the file's name without .txt (app::resultFileStem): "S", then "S+2", "S+3"...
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
  std::uint64_t closed_idle = 0;           // nothing for limits.idle_timeout_s
  std::uint64_t closed_exit = 0;           // open when the recorder stopped
  std::uint64_t refused_frames = 0;        // frames that would have opened a file beyond limits.max_streams
  std::uint64_t refused_streams = 0;       // distinct streams refused (at least: names are remembered boundedly)
  std::uint64_t dds_rejected = 0;          // samples DDS dropped: the reader's instance table was full
  std::uint64_t log_lines_held_back = 0;   // warning lines not printed (rate limit); counted above
  std::uint64_t files_not_listed = 0;      // beyond kMaxListedFiles
  std::vector<RecordedStream> streams;     // one per file, in the order they were closed
  double arrival_span_s = 0.0;  // first to last message
  double arrival_fps = 0.0;     // the rate the pipeline sustained
  std::uint64_t dropped = 0;    // reader queue overflows
  std::uint64_t lost = 0;       // samples DDS reported lost before they reached the recorder
  // Samples that did not deserialize or did not fit their type (a stream name longer than
  // kMaxStreamName...: cort/dds/guarded_type.hpp), refused before the queue.
  std::uint64_t refused = 0;
  std::uint64_t unrecordable = 0;            // frames not written: their stream's file could not be made
  std::uint64_t invalid_configurations = 0;  // cort/tracker_config samples that failed validation, ignored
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
  // How long a frame waits for its configuration, and at exit how long frames still waiting may.
  static constexpr std::chrono::milliseconds kConfigurationWait{2000};
  static constexpr std::chrono::milliseconds kConfigurationGrace{1000};
  // Messages taken at most before the files are flushed.
  static constexpr int kBatch = 256;

 private:
  using TracksReader = dds::Reader<msg::TrackFrame, msg::TrackFramePubSubType>;
  using ConfigReader = dds::Reader<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>;
  using Clock = std::chrono::steady_clock;
  using Received = dds::Received<msg::TrackFrame>;
  // An open file: one run of one stream from one tracker.
  struct StreamFile {
    app::ResultFile* file = nullptr;
    std::string key;          // writer_'s name for it: its path
    std::string name;         // RecordedStream::stream
    std::uint32_t index = 0;  // the stream's files before this one
    std::uint32_t run = 0;
    std::int64_t last = 0;    // the last frame written (the first to come, before it is written)
    std::uint64_t gaps = 0, missing_frames = 0;
    Clock::time_point last_arrival;
    bool dirty = false;       // written since the last flush
  };
  // Open files by stream and tracker (the cort/tracks writer).
  using FileKey = std::pair<std::string, dds::WriterId>;
  using Streams = std::map<FileKey, StreamFile>;
  // A stream with open files: the index its next file gets, and how many are open.
  struct StreamIndex {
    std::uint32_t next = 0;
    std::size_t open = 0;
  };
  // A KITTI frame waiting for its configuration.
  struct Unconfigured {
    Received received;
    Clock::time_point since;
  };

  bool finished() const;
  void onMessage(Received&& received, Clock::time_point now);

  // The configuration side (class names by fingerprint):
  // Takes the configurations received (waiting up to `timeout` for one), then records the
  // waiting frames that now have theirs.
  void takeConfigurations(std::chrono::milliseconds timeout = std::chrono::milliseconds(0));
  // The class table of the frame's configuration; null when it has not arrived (KITTI only) and
  // the frame has a row to name.
  const ClassNames* classesOf(const msg::TrackFrame& message) const;
  void await(Received&& received, Clock::time_point now);
  void unwait(const std::string& stream);  // one frame of `stream` waits no more
  void giveUp(const msg::TrackFrame& message, const std::string& when);
  // Gives up the frames that waited kConfigurationWait for their configuration.
  void giveUpWaiting(Clock::time_point now);

  // The file side:
  // A frame whose class names are known: converted, checked, and written or closing its file.
  void record(const Received& received, const ClassNames& classes, Clock::time_point now);
  // The file the frame goes to: its stream's open one from that tracker, or a new one (none
  // open, a new run, a frame number going back). nullptr for a frame number that came again, or
  // a new file beyond limits.max_streams (counted, logged).
  StreamFile* fileFor(const Received& received, Clock::time_point now);
  // Writes record()'s tracks_ and reported_.
  void write(StreamFile& s, std::int64_t frame, const ClassNames& classes);
  // Closes and forgets the stream's file.
  void close(Streams::iterator stream, FileEnd why);
  // Closes the files whose stream sent nothing for limits.idle_timeout_s.
  void closeIdleFiles(Clock::time_point now);
  // Flushes the files written since the last flush.
  void flush();
  void reportDdsRejections();
  void finish();
  // cort/health's figures: frames written; dropped and lost tracks; invalid: frames skipped,
  // refused (beyond max_streams), unrecordable, and configurations and samples refused.
  dds::HealthFigures healthFigures() const;

  RecordNodeOptions options_;
  std::ostream& log_;
  std::atomic<bool> stop_{false};
  app::ResultWriter writer_;
  dds::Participant participant_;
  std::unique_ptr<dds::HealthPublisher> health_;  // cort/health, fed by run()
  std::unique_ptr<ConfigReader> configs_;
  std::unique_ptr<TracksReader> reader_;
  std::map<std::uint64_t, ClassNames> tables_;  // class names by configuration fingerprint
  std::deque<std::uint64_t> table_order_;       // fingerprints, oldest first (kMaxConfigurations)
  std::deque<Unconfigured> unconfigured_;       // KITTI frames waiting for their configuration
  std::map<std::string, std::size_t> waiting_;  // per stream: how many of them
  std::set<std::uint64_t> given_up_;            // fingerprints whose frames were given up (reported once)
  const ClassNames no_classes_;                 // MOT rows, and frames without a row
  // The frame being recorded: its tracks and which are rows (Track.reported); reused.
  std::vector<TrackReport> tracks_;
  std::vector<bool> reported_;
  Streams streams_;       // open files, by stream and tracker
  std::map<std::string, StreamIndex> indices_;  // streams with open files
  app::StreamRuns runs_;  // how many files ended streams had
  app::RecentNames refused_names_;
  Clock::time_point next_idle_check_{};
  std::uint64_t dds_rejected_reported_ = 0;
  app::RateLimitedLog warnings_;
  app::LatencyHistogram latencies_;  // fixed memory however long the recording runs
  Clock::time_point first_arrival_, last_arrival_;
  RecordSummary summary_;
};

// The summary's lines (one per file unless `quiet`, then the totals, gaps, repeats, latency).
void printSummary(const RecordSummary& summary, bool quiet, std::FILE* out);
nlohmann::json toJson(const RecordSummary& summary);

}  // namespace cort::tools
