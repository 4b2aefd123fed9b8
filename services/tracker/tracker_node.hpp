#pragma once
// TrackerNode: the thin glue of the cort-tracker service between the DDS topics and the CORT core.
//
//   cort/detections ─┐  (listener threads only queue)
//                    ├─> ingest ─> StreamJoiner ─> solve (one cort::Tracker per stream) ─> publish ─> cort/tracks
//   cort/embeddings ─┘                             (streams in parallel on one WorkerPool)
//
// The thread that calls run() pops the queues (blocking at most until the joiner's next
// deadline), validates each message and joins detections with their embeddings per stream and
// frame. The frames the joiner releases in one loop iteration are then tracked in parallel, one
// task per stream on the node's WorkerPool (config.threads threads, shared by every stream's
// Tracker: the groups of a Tracker inside a stream task, and a big group's components, are
// batches nested in it, which idle workers take); a stream's frames stay in order. Each runs exactly the core that cort-track runs
// (Tracker::step). Then, on the run() thread and in release order (stream name, then frame), one
// Tracks message per frame is published with the Detections message's stamp_ns, so a subscriber
// can measure end-to-end latency. Results do not depend on the thread count.
//
// Lazy re-ID (config.reid.mode lazy, with expect_embeddings; docs/dds-interface.md): the joiner
// releases frames without waiting for embeddings, and track() steps them one at a time on the
// run() thread: Tracker::prepare (stage 1), an EmbeddingRequest on cort/embedding_requests for
// the rows it names (none sent when none is needed), a wait of at most reid_wait for cort-reid's
// EmbeddingFrame (taken from the embeddings reader directly), those rows filled, Tracker::step.
// One request is outstanding at a time, so the wait bounds each frame and nothing else waits.
//
// The steps are separate on purpose: solve() is the only place that produces a FrameResult from
// a frame. With --remote-groups, each new stream's Tracker gets a cort::FailoverSolver for every
// remote group, in front of a DdsGroupSolver (dds_group_solver.hpp: send a GroupFrame, wait for
// the GroupTracks) with a local ClassSolver to fail over to; a FailoverLog prints and counts the
// switches. Ingest and publish are untouched and the merge, with the global ids, stays in the
// Tracker.
//
// Time and runs (tracking_clock.hpp): each stream's Tracker is stepped on its tracking clock,
// the DetectionFrame's number unless frame_rate and stamp_ns count the frames in between;
// published TrackFrames carry the DetectionFrame's own number. A stream's run ends with an
// end_of_stream DetectionFrame or a frame number that goes back (the publisher restarted): its
// frames still waiting for embeddings are tracked (IoU-only if need be), one TrackFrame with
// end_of_stream true lists its live tracks as Deleted, remote solvers are told (a GroupFrame
// with end_of_stream), and the stream is forgotten (its DDS instances unregistered once
// acknowledged); the next frame starts run + 1 with a fresh Tracker (ids start again). Memory is
// bounded by the streams running, not those ever seen (app::StreamRuns remembers only the run
// numbers of a bounded number of ended streams).
//
// Streams come and go (app::StreamLimits): at most `limits.max_streams` are held at once. A
// message of a new stream beyond is refused (counted, logged naming the stream and frame) and the
// others are served as before. A stream with no message for `limits.idle_timeout_s` expires: its
// run ends as with end_of_stream (its TrackFrame end_of_stream included), which frees its
// state, its DDS instances and its place. Instances on the input topics are the publishers' to
// unregister (Fast DDS frees a reader's instance only then: cort/dds qos.hpp); samples DDS drops
// for a full instance table are counted (dds_rejected) and logged.
//
// Frame order per stream (frame numbers of DetectionFrames): a number equal to the run's last is a
// duplicate: dropped and counted. A number below it means the publisher restarted: the run ends
// (the restart rule above). A step of more than `max_frame_gap` frames after it (the tracking
// clock's step: the numbers, or the stamps with a frame rate) is an absurd jump: counted and
// treated as a restart too, so a gap is never stepped past that bound and one bogus number
// costs one run, never the stream (its next frames start a new run). Embeddings carry no run and
// are joined per frame number (stream_joiner.hpp). Every refusal goes through one rate-limited
// log (app::RateLimitedLog): lines per kind are bounded, the counts are all in the summary.
//
// Invalid input never stops the service: a message that fails cort::dds::validate or that
// Tracker::step rejects (std::invalid_argument, e.g. an unknown class id) is reported on the log
// stream with its topic, stream, frame and field, counted, and skipped.
//
// The configuration travels with the data (tracker_configuration.hpp): the constructor publishes
// it once on cort/tracker_config (TRANSIENT_LOCAL: later subscribers get it too), every TrackFrame,
// GroupFrame and SolverStatus carries its fingerprint, a remote solver announcing another
// fingerprint is not used (dds_group_solver.hpp), and a DetectionFrame whose class_names differ
// from the configured classes is rejected: one error per stream naming both tables, then counted.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cort/dds/health.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/app/latency_histogram.hpp"
#include "cort/app/reported_track_count.hpp"
#include "cort/app/rate_limited_log.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/app/stream_runs.hpp"
#include "cort/tracker/class_names.hpp"
#include "cort/offline/fixed_lag_refiner.hpp"
#include "cort/tracker/tracker.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cort/tracker/worker_pool.hpp"
#include "cortPubSubTypes.h"
#include "tracker/dds_group_solver.hpp"
#include "tracker/failover_log.hpp"
#include "tracker/stream_joiner.hpp"
#include "tracker/tracking_clock.hpp"

namespace cort::service {

struct TrackerNodeOptions {
  TrackerConfig config;                 // validated by the caller or by the first Tracker
  TrackerMode mode = TrackerMode::Cort; // the mode applied to `config`: published with it
  int domain = -1;                      // < 0: CORT_DOMAIN_ID, else 0
  std::string security;                 // security profile directory; empty: CORT_SECURITY, else none
  bool expect_embeddings = false;       // subscribe cort/embeddings and join them
  std::chrono::microseconds join_wait{20000};
  // Lazy re-ID (config.reid.mode lazy, with expect_embeddings): the longest wait for the answer
  // to a frame's EmbeddingRequest; then the frame's stage 2 runs without embeddings (counted).
  std::chrono::microseconds reid_wait{50000};
  dds::Reliability reliability = dds::Reliability::Reliable;  // cort/detections and cort/embeddings
  std::uint64_t max_frames = 0;         // stop after this many tracked frames; 0 = never
  double idle_timeout_s = 0.0;          // stop this long after the last input (once some came); 0 = never
  std::size_t log_burst = 20;           // error lines per kind at once, then one a second (app::RateLimitedLog)
  std::ostream* log = nullptr;          // errors and warnings; nullptr = std::cerr
  // Class groups solved by cort-solver processes ({"all"} = every group); empty = all local.
  std::vector<std::string> remote_groups;
  std::chrono::milliseconds solver_timeout{500};  // longest wait for a remote answer, then failover
  // A failover goes on from the solver's last published state plus the frames since, and a
  // hand-back sends the solver the group's tracks, so ids continue (FailoverSolver, Recovery::On);
  // off: the group restarts empty at each switch.
  bool state_recovery = true;
  // A second topic, cort/tracks/refined: each frame's tracks `fixed_lag` frames later, refined
  // with the frames after it (FixedLagRefiner: offline.* within the lag); none: not published.
  std::optional<std::size_t> fixed_lag;
  // Frames of a stream in flight to its remote solvers at once (Tracker::submit / collect): 1 is
  // one round trip per frame; more lets the solvers work on the next frames while an answer
  // travels. Bounded (1..Tracker::kMaxInFlight); the tracks are the same at any depth. The
  // default is 1: a failover or a solver's refusal then costs one frame's wait, as the existing
  // failover tests expect (StreamLimits.ASolverRefusesTheRestOfARunThatExpiredThere counts one
  // refused frame); 16 is what full-speed replays want (tools/bench-pipeline.sh uses it).
  std::size_t pipeline_depth = kDefaultPipelineDepth;
  static constexpr std::size_t kDefaultPipelineDepth = 16;
  std::chrono::milliseconds wait_solvers{10000};  // start-up wait for every remote group's solver
  // Start-up: subscribe to the input only once this many cort/tracks readers are matched (up to
  // wait_subscribers_timeout), so no tracks are published before the recorder listens and a
  // replay that waits for its own subscribers starts only when the whole chain is up.
  int wait_subscribers = 0;
  // cort/tracks waits for the slowest reader instead of letting it lose frames (SlowReader in qos.hpp).
  bool lossless = false;
  // How the input and remote-answer readers wait: Block, or Spin (no wake-up latency, a busy core).
  dds::WaitMode wait_mode = dds::WaitMode::Block;
  std::chrono::milliseconds wait_subscribers_timeout{10000};
  // Streams held at once and their idle expiry (app::StreamLimits); the DDS endpoints' instance
  // limits follow max_streams (twice as many on the writers: ended streams wait there for their
  // readers' acknowledgments before they are unregistered).
  app::StreamLimits limits;
  // A step of more than this many frames after the run's last is an absurd jump: a restart (see above).
  std::int64_t max_frame_gap = 1000;
  // Told once start-up is done, which is what "ready" means for a Type=notify unit
  // (docs/operating.md): the participant, the writers and the input readers exist, the
  // configuration is published, and every remote group's solver is matched both ways and
  // announced, or its --wait-solvers ran out (`status` then names the groups solved here); and
  // told when run() leaves its loop to stop. cort-tracker's main() passes them to systemd
  // (cort_systemd); empty: not told.
  std::function<void(const std::string& status)> on_ready;
  std::function<void(const std::string& status)> on_stopping;
  // Seconds between cort/health samples (cort/dds health.hpp), published from run()'s loop; 0: none.
  double health_period_s = 1.0;
};

struct TrackerNodeSummary {
  std::uint64_t config_fingerprint = 0;  // of the configuration published on cort/tracker_config
  std::uint64_t frames = 0;             // tracked and published
  std::size_t streams = 0;              // streams tracked (a stream's first run)
  std::uint64_t runs = 0;               // runs tracked: a stream that restarts counts once per run
  std::uint64_t runs_ended_end_of_stream = 0;  // by an end_of_stream DetectionFrame
  std::uint64_t runs_ended_restart = 0;        // by a frame number below the run's last
  std::uint64_t runs_ended_jump = 0;           // by a frame number more than max_frame_gap above it
  std::uint64_t runs_ended_idle = 0;           // by the stream's idle expiry
  std::uint64_t expired_streams = 0;           // streams expired (also those that had tracked nothing)
  std::size_t max_streams = 0;                 // the limit (limits.max_streams)
  std::size_t streams_open = 0;                // held at the end
  std::size_t streams_peak = 0;                // held at once, at most
  std::uint64_t refused_frames = 0;            // messages of streams beyond max_streams (detections and embeddings)
  std::uint64_t refused_streams = 0;           // distinct streams refused (at least: names are remembered boundedly)
  std::uint64_t dds_rejected = 0;              // input samples DDS dropped: its instance table was full
  std::uint64_t duplicate_frames = 0;          // a frame number equal to the run's last, dropped
  std::uint64_t frame_jumps = 0;               // steps of more than max_frame_gap frames (each ends a run)
  std::uint64_t log_lines_held_back = 0;       // error lines not printed (rate limit); each was counted above
  std::uint64_t tracks = 0;             // distinct reported track ids, summed over streams and runs
  std::uint64_t iou_only_late = 0;      // embeddings expected, not there within --join-wait-ms
  std::uint64_t iou_only_overflow = 0;  // released early because too many frames waited
  std::uint64_t iou_only_skipped = 0;   // the re-ID said none (dimension 0), or a later frame was joined first
  std::uint64_t iou_only_run_end = 0;   // the stream's run ended before their embeddings came
  std::uint64_t invalid_frames = 0;     // detections rejected by validation or Tracker::step
  std::uint64_t class_table_mismatches = 0;  // of those: class_names differ from the configured classes
  std::uint64_t invalid_embeddings = 0;
  std::uint64_t stale_embeddings = 0;   // arrived after their frame was tracked
  std::uint64_t mismatched_embeddings = 0;
  std::uint64_t dropped = 0;            // reader queue overflows (the service fell behind)
  std::uint64_t lost = 0;               // input samples DDS reported lost before they reached us
  // Samples that did not deserialize or did not fit their type (a key longer than its bound...:
  // cort/dds/guarded_type.hpp), on any of the tracker's readers: refused before the queue.
  std::uint64_t refused_samples = 0;
  std::uint64_t invalid_statuses = 0;   // cort/solver_status announcements that failed validation, ignored
  std::uint64_t publish_failures = 0;
  double step_mean_us = 0.0;            // Tracker::step (FrameResult::total_us)
  double step_p99_us = 0.0;
  double step_max_us = 0.0;
  std::uint64_t failovers = 0;          // switches of a remote group to a local solver (failover_log.hpp)
  std::uint64_t handbacks = 0;
  std::uint64_t remote_frames = 0;      // group frames answered by a remote solver
  std::uint64_t state_recoveries = 0;   // failovers whose tracks and ids went on (a state, or no live track)
  std::uint64_t state_losses = 0;       // failovers with state recovery on that restarted empty
  std::uint64_t refused_states = 0;     // cort/group/<g>/state samples refused (dds_group_solver.hpp)
  // Remote answers refused: for no frame in flight (late after a failover, a duplicate, another
  // run, a stream never asked about) or out of order (dds_group_solver.hpp).
  std::uint64_t refused_answers = 0;
  std::uint64_t pipeline_peak = 0;       // most frames of one stream in flight to its remote groups at once
  std::uint64_t failover_in_flight = 0;  // most frames in flight after the failed one at a failover
  // Lazy re-ID: frames stepped lazily, requests sent, detections asked for, frames whose answer
  // did not come within reid_wait (stepped without embeddings), answers that did not list the
  // asked-for detections or did not fit the frame (stepped without embeddings), answers that came
  // too late or for no waiting frame (dropped), and the wait per request (p50, p99, µs).
  bool lazy_reid = false;
  std::uint64_t reid_frames = 0, reid_requests = 0, reid_requested = 0, reid_timeouts = 0, reid_mismatched = 0;
  std::uint64_t reid_stale_answers = 0;
  double reid_wait_p50_us = 0.0, reid_wait_p99_us = 0.0;
  double step_p50_us = 0.0;
};

class TrackerNode {
 public:
  using Clock = std::chrono::steady_clock;
  using DetectionsReader = dds::Reader<msg::DetectionFrame, msg::DetectionFramePubSubType>;
  using EmbeddingsReader = dds::Reader<msg::EmbeddingFrame, msg::EmbeddingFramePubSubType>;
  using TracksWriter = dds::Writer<msg::TrackFrame, msg::TrackFramePubSubType>;
  using StatusWriter = dds::Writer<msg::SolverStatus, msg::SolverStatusPubSubType>;
  using ConfigWriter = dds::Writer<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>;
  using RequestsWriter = dds::Writer<msg::EmbeddingRequest, msg::EmbeddingRequestPubSubType>;

  // Creates the participant, the writers and the remote groups' links, publishes the
  // configuration on cort/tracker_config and announces one SolverStatus per local class group.
  // The input readers come later, in run(), after the start-up waits.
  // Throws std::invalid_argument for a bad configuration or domain, std::runtime_error when DDS
  // entities cannot be created.
  explicit TrackerNode(TrackerNodeOptions options);
  ~TrackerNode();
  TrackerNode(const TrackerNode&) = delete;
  TrackerNode& operator=(const TrackerNode&) = delete;

  // Start-up (remote solvers, then wait_subscribers tracks readers, then the input readers), then
  // runs until stop(), cort::dds::shutdownRequested(), max_frames or the idle timeout, then waits
  // (up to `ack_timeout`) for every tracks reader to acknowledge what was published.
  void run(std::chrono::milliseconds ack_timeout = std::chrono::milliseconds(5000));
  // Ends run() within one input poll (100 ms). Safe from any thread.
  void stop() { stop_ = true; }

  TrackerNodeSummary summary() const;
  int domainId() const { return participant_.domainId(); }
  const std::string& securityProfile() const { return participant_.securityProfile(); }  // empty: unsecured
  // Names of the groups solved remotely.
  std::vector<std::string> remoteGroups() const;
  // Threads of the pool shared by every stream's Tracker (config.threads; 0 = one per core).
  int threads() const { return pool_.threads(); }
  // The fingerprint of the published configuration (tracker_configuration.hpp).
  std::uint64_t configFingerprint() const { return config_fingerprint_; }

 private:
  // A frame waiting in the joiner: its stamp and its number on the stream's tracking clock.
  struct Waiting {
    std::int64_t frame = 0;
    std::int64_t stamp_ns = 0;
    std::int64_t clock = 0;
  };
  // One camera's current run: its tracker (created on its first frame), the frames waiting in the
  // joiner (same order: the joiner releases each stream in arrival order) and its counters.
  struct StreamState {
    std::unique_ptr<Tracker> tracker;
    std::deque<Waiting> stamps;                                // waiting in the joiner
    std::uint32_t embedding_dimension = 0;                     // fixed by the first embeddings message
    app::ReportedTrackCount reported;                               // distinct ids published
    std::uint32_t run = 0;                                     // TrackFrame.run
    TrackingClock clock;                                       // of the frames accepted (arrival order)
    const FrameResult* last = nullptr;  // the Tracker's result for the last tracked frame (its live tracks)
    std::int64_t last_tracked = 0;      // that frame's DetectionFrame number
    // The last non-empty DetectionFrame.class_names seen and whether it is the configured table
    // (checked again only when it changes).
    std::vector<std::string> class_table;
    bool class_table_matches = true;
    bool class_table_reported = false;  // its mismatch was logged (once per stream)
    Clock::time_point last_input;       // its last message (idle expiry)
    std::int64_t last_stamp_ns = 0;     // its last DetectionFrame's stamp
    // --fixed-lag: the run's refiner, and the frames in it not refined yet: their DetectionFrame
    // number and stamp (the refiner gives back their tracking-clock number).
    std::unique_ptr<FixedLagRefiner> refiner;
    struct Lagged {
      std::int64_t number = 0, stamp_ns = 0;
    };
    std::deque<Lagged> lagged;
  };
  enum class RunEnd { EndOfStream, Restart, Jump, Idle };

  void publishConfiguration();
  void announceSolvers();
  // False (the frame is rejected, counted, the first time per stream logged) when the frame's
  // non-empty class_names differ from the configured classes.
  bool checkClassTable(StreamState& stream, const msg::DetectionFrame& message);
  // The start-up waits, then the input readers (cort/detections, cort/embeddings).
  void startUp();
  // Pops what the readers queued, blocking at most until `until`. Returns true if anything came.
  bool ingest(Clock::time_point until);
  void onDetections(const msg::DetectionFrame& message, Clock::time_point now);
  void onEmbeddings(const msg::EmbeddingFrame& message, Clock::time_point now);
  // The stream's state, created (with its next run number) when it has none; nullptr when a new
  // state would be one more than limits.max_streams (then the message is refused: counted,
  // logged). `topic` and `frame`: the message's, for the refusal.
  StreamState* streamState(const std::string& stream, const char* topic, std::int64_t frame, Clock::time_point now);
  // The state `message` (a valid frame) belongs to: its stream's run, or a new run when the frame
  // number goes back or jumps absurdly ahead; nullptr when the frame is dropped (a duplicate, a
  // refused stream), counted and logged.
  StreamState* runOf(const msg::DetectionFrame& message, Clock::time_point now);
  // Ends the runs of streams idle for limits.idle_timeout_s (checked a few times a timeout).
  void expireIdleStreams(Clock::time_point now);
  // Logs the input samples DDS dropped for a full instance table since the last call.
  void reportDdsRejections();
  // Ends the stream's run (see the header comment) and forgets the stream. `stamp_ns`: of the
  // message that ended it; `next_frame`: the frame that starts the next run (Restart, Jump).
  // Nothing to do for a stream without state.
  void endRun(const std::string& stream, std::int64_t stamp_ns, RunEnd why, std::int64_t next_frame = 0);
  // The run's last message: every live track of the last tracked frame, as Deleted.
  void publishRunEnd(const std::string& stream, const StreamState& s, std::int64_t stamp_ns);
  // At exit: remote solvers forget the streams (GroupLink::endStream).
  void forgetRemoteStreams();
  // The frames the stream's refiner still holds, refined with what the run gave (finish), on
  // cort/tracks/refined: at the run's end, and at a stop (--frames, a signal, the idle timeout),
  // where the runs do not end but its consumers should get the frames cort/tracks got (as far as
  // the writer's history takes them: after a signal --lossless no longer waits for a slow reader).
  void publishRefinedRest(const std::string& stream, StreamState& s);
  // Unregisters the DDS instances of ended streams once their samples are acknowledged
  // (dds::Writer::unregisterWhenAcknowledged): a writer holds a bounded number at once.
  void unregisterEndedStreams();
  // Takes every embeddings message already queued (a run's last frames may be waiting for them).
  void drainEmbeddings();
  // One released frame between solve and publish.
  struct FrameJob {
    JoinedFrame* joined = nullptr;  // its frame.number: the tracking clock's
    StreamState* stream = nullptr;
    std::int64_t number = 0;        // the DetectionFrame's frame number
    std::int64_t stamp_ns = 0;
    msg::TrackFrame message;  // what publish() sends
    std::vector<msg::TrackFrame> refined;  // --fixed-lag: sent on cort/tracks/refined after it
    double step_us = 0.0;
    std::string error;        // not empty: the frame was rejected
  };

  // Tracks the frames the joiner released (grouped by stream, each stream in arrival order),
  // stopping at max_frames, and publishes them in that order.
  void track(std::vector<JoinedFrame>& released);
  // jobs_[begin, end): one task per stream on the pool.
  void solveInParallel(std::size_t begin, std::size_t end);
  // One stream's jobs (jobs_[order_[first..last)]), pipelined: each frame submitted as soon as
  // the stream's Tracker takes it (at most pipeline_depth in flight), results collected in order;
  // at the depth, collected down to half of it, so that the remote groups get batches.
  void solvePipelined(std::size_t first, std::size_t last);
  // The result of `job`'s frame, as solve() fills it.
  void fill(FrameJob& job, const FrameResult& result);
  void refuse(FrameJob& job, const std::invalid_argument& e);
  std::unique_ptr<Tracker> makeTracker(const std::string& stream, std::uint32_t run);
  // The tracking itself: Tracker::step (remote groups through their FailoverSolver), on a pool
  // thread. Fills job.message, or job.error when the frame is rejected.
  void solve(FrameJob& job);
  // Lazy re-ID (on the run() thread, one frame at a time): prepare, ask cort-reid for the rows
  // prepare() names, wait at most reid_wait for the answer, fill those rows. Returns the frame to
  // step (the joined one with its rows filled, or without embeddings after a timeout).
  void askForEmbeddings(FrameJob& job);
  // The answer to (stream, frame) from cort/embeddings within `deadline`, or null.
  std::optional<msg::EmbeddingFrame> awaitAnswer(const std::string& stream, std::int64_t frame, Clock::time_point deadline);
  void publish(const msg::TrackFrame& message);  // on cort/tracks
  void publish(const msg::TrackFrame& message, TracksWriter& writer);
  // --fixed-lag: the refined frames `rows` of `stream`'s run as cort/tracks/refined messages.
  void toRefinedMessages(StreamState& s, const std::string& stream, std::vector<OfflineTrackBuffer::FrameRows> rows,
                         std::vector<msg::TrackFrame>& out) const;
  // Counts and logs (rate-limited per `kind`) a skipped message; make_line builds the text after
  // "cort-tracker: skipped: " only when it is printed.
  template <class MakeLine>
  void error(std::uint64_t& counter, const char* kind, MakeLine&& make_line) {
    ++counter;
    errors_.print(kind, std::forward<MakeLine>(make_line));
  }
  void error(std::uint64_t& counter, const std::string& message) {
    error(counter, "invalid", [&] { return message; });
  }
  bool finished() const { return options_.max_frames > 0 && frames_ >= options_.max_frames; }
  // The writers' instance limit: the streams held, and as many ended ones waiting for their
  // readers' acknowledgments before they are unregistered.
  std::int32_t writerStreams() const { return static_cast<std::int32_t>(2 * options_.limits.max_streams); }
  bool stopping() const;  // stop() or SIGINT/SIGTERM
  // cort/health's figures: frames tracked; dropped and lost input; invalid: frames and embeddings
  // refused by validation or the tracker, samples refused by their type, frames of streams
  // beyond max_streams. Read on the run() thread (the counters' own; the readers' are atomic).
  dds::HealthFigures healthFigures() const;

  TrackerNodeOptions options_;
  std::ostream& log_;
  WorkerPool pool_;  // before streams_: their Trackers run on it
  dds::Participant participant_;
  std::unique_ptr<DetectionsReader> detections_;
  std::unique_ptr<EmbeddingsReader> embeddings_;
  std::unique_ptr<TracksWriter> tracks_;
  std::unique_ptr<TracksWriter> refined_;  // --fixed-lag only
  std::unique_ptr<StatusWriter> status_;
  std::unique_ptr<ConfigWriter> config_writer_;
  std::unique_ptr<RequestsWriter> requests_;  // lazy re-ID only
  std::unique_ptr<dds::HealthPublisher> health_;  // cort/health, fed by run()
  bool lazy_ = false;                         // config.reid.mode lazy and expect_embeddings
  std::uint64_t reid_frames_ = 0, reid_requests_ = 0, reid_requested_ = 0, reid_timeouts_ = 0, reid_mismatched_ = 0;
  std::uint64_t reid_stale_answers_ = 0;
  app::LatencyHistogram reid_wait_us_;
  ClassNames classes_;                   // the configured class table
  std::uint64_t config_fingerprint_ = 0;  // of the published configuration
  StreamJoiner joiner_;
  std::map<std::string, StreamState> streams_;
  app::StreamRuns ended_runs_;  // run numbers of ended streams
  std::atomic<bool> stop_{false};
  // Remote groups: group index -> its link (with the status monitor they share).
  std::unique_ptr<SolverMonitor> monitor_;
  std::map<std::size_t, std::unique_ptr<GroupLink>> links_;
  std::unique_ptr<RemoteStats> remote_stats_;
  std::vector<FrameJob> jobs_;                             // this iteration's frames
  std::vector<std::size_t> order_;                         // jobs_ indices grouped by stream
  std::vector<std::pair<std::size_t, std::size_t>> runs_;  // per stream: a range of order_

  std::uint64_t frames_ = 0;
  std::uint64_t invalid_frames_ = 0;
  std::uint64_t invalid_embeddings_ = 0;
  std::uint64_t class_table_mismatches_ = 0;
  std::uint64_t publish_failures_ = 0;
  std::uint64_t streams_started_ = 0, runs_started_ = 0;
  std::uint64_t runs_ended_end_of_stream_ = 0, runs_ended_restart_ = 0;
  std::uint64_t ended_tracks_ = 0;  // distinct reported ids of the runs that ended
  std::uint64_t runs_ended_jump_ = 0, runs_ended_idle_ = 0, expired_streams_ = 0;
  std::uint64_t refused_frames_ = 0, duplicate_frames_ = 0, frame_jumps_ = 0;
  std::uint64_t dds_rejected_reported_ = 0;  // dds_rejected already logged
  std::size_t streams_peak_ = 0;
  app::RecentNames refused_names_;  // streams refused and not admitted since (refused_streams)
  std::uint64_t refused_streams_ = 0;
  Clock::time_point next_expiry_check_{};
  app::RateLimitedLog errors_;
  app::LatencyHistogram step_us_;
};

}  // namespace cort::service
