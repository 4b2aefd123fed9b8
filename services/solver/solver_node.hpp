#pragma once
// SolverNode: cort-solver's process, one class group of cort-tracker's streams solved in its own
// process. Subscribes cort/group/<group>/frames, runs one cort::ClassSolver per stream exactly as
// the tracker's local solver would, and publishes cort/group/<group>/tracks. It announces itself
// on cort/solver_status (active once a tracker is matched both ways, with the fingerprint of the
// configuration it runs). See README.md.
//
// The configuration is the tracker's (tracker_configuration.hpp). Without one of its own the
// node adopts the first valid one a cort-tracker publishes on cort/tracker_config, and only then
// creates the group's endpoints. With one of its own (-c, --set, -g, -m) it serves at once and
// refuses loudly what differs: a tracker's configuration with another fingerprint gets one error
// line (both fingerprints, the first differing key), and a GroupFrame whose config_fingerprint is
// not the solver's is not solved (counted, one line per fingerprint).
//
// State (cort/group/<group>/state, group_state.hpp): every state_period frames of a stream (and
// at most one every 10 ms per stream) the node publishes its solver's state, so that the tracker can go on from it should this process
// or its host die. A GroupFrame with a resume state (a hand-back with state recovery) replaces
// the stream's solver's tracks with it before its frames are solved; a state that does not suit
// the group refuses the batch (counted; the tracker gets no answer and goes on itself).
//
// Runs: a GroupFrame with end_of_stream true drops the stream's ClassSolver (memory is bounded
// by the streams running), and a GroupFrame whose run differs from the stream's solver's, or
// that comes from another tracker (another group-frames writer: a restarted tracker starts its
// runs at 0 again), starts a fresh one (its answers carry the run).
//
// Streams (app::StreamLimits): at most limits.max_streams ClassSolvers at once; a frame of one
// more stream is refused (counted, logged: the tracker gets no answer and solves that stream's
// group itself, FailoverSolver). A stream whose frames stopped for limits.idle_timeout_s (a
// tracker that went without ending its runs) is dropped and its cort/group/<g>/tracks instance
// unregistered. Its run (and tracker) is remembered (boundedly): a later frame of that same run is refused,
// never solved by a fresh solver, whose tracks would not be the run's (the tracker fails over
// and starts the group afresh with new ids).
//
// run() adopts (when it must), then serves until stop() (any thread) or SIGINT/SIGTERM
// (cort::dds::shutdownRequested()), then waits briefly for the tracker to acknowledge the last
// tracks.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "cort/app/rate_limited_log.hpp"
#include "cort/app/stream_limits.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/health.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/tracker/class_groups.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker_config.hpp"
#include "cortPubSubTypes.h"

namespace cort::service {

struct SolverNodeOptions {
  // The configuration to run (dds::pipelineConfig of -c, --set, -g, -m); none: adopt the
  // tracker's from cort/tracker_config.
  std::optional<config::CortConfig> config;
  std::string group;     // the class group to solve, by name
  int domain = -1;
  std::string security;  // security profile directory; empty: CORT_SECURITY, else none
  // Adopting: the longest wait for a cort/tracker_config sample; zero: no limit.
  std::chrono::milliseconds wait_config{60000};
  bool busy_poll = false;
  bool progress = true;  // start-up and "active" lines on the log
  std::ostream* log = nullptr;  // nullptr = std::cerr
  // Streams held at once and their expiry: longer than cort-tracker's 10 s by default, so that a
  // live tracker's end of run comes first.
  app::StreamLimits limits = {app::StreamLimits::kDefaultMaxStreams, 30.0};
  // Told once the solver serves its group (its configuration, own or adopted, and its group
  // topics are there), which is "ready" for a Type=notify unit: a solver cannot wait for the
  // tracker to match it, since the tracker waits for its solvers before it is ready itself
  // (docs/operating.md); and told when run() leaves its loop. empty: not told.
  std::function<void(const std::string& status)> on_ready;
  std::function<void(const std::string& status)> on_stopping;
  // Seconds between cort/health samples (cort/dds health.hpp), published from run()'s loop; 0: none.
  double health_period_s = 1.0;
  // Frames of a stream between two published states (cort/group/<group>/state; at most one
  // every 10 ms per stream); 0: none (a failover then restarts the group empty).
  std::uint32_t state_period = kDefaultStatePeriod;
  static constexpr std::uint32_t kDefaultStatePeriod = 10;
};

struct SolverSummary {
  std::string group;
  std::string solver_id;  // "<host>:<pid>:<group>"
  int domain = 0;
  std::string config_fingerprint;  // of the configuration it runs (16 hex digits; empty: none adopted)
  std::string config_source;       // "own" or "adopted from cort-tracker <host>:<pid>"
  std::uint64_t solved = 0;   // frames solved and published
  std::uint64_t batches = 0;  // GroupFrame batches solved (solved / batches: frames per batch)
  std::uint64_t invalid = 0;  // frames skipped (did not convert, or another group's; a refused batch counts its frames)
  std::uint64_t refused_batches = 0;  // GroupFrame batches refused as a whole (invalid: too long, a bad frame, another group)
  std::uint64_t refused_frames = 0;          // GroupFrames of another configuration, not solved
  std::uint64_t refused_configurations = 0;  // trackers' configurations seen that differ from its own
  std::uint64_t publish_failures = 0;
  std::uint64_t states_published = 0;  // cort/group/<group>/state samples
  std::uint64_t resumed = 0;           // batches that carried the tracker's state (hand-backs), restored
  std::uint64_t refused_resumes = 0;   // such states that did not suit the group: their batch refused
  std::size_t streams = 0;    // streams with a solver at the end
  std::uint64_t runs_ended = 0;    // streams dropped by an end_of_stream GroupFrame
  std::uint64_t runs_replaced = 0;  // a frame of another run replaced a stream's solver (no end_of_stream seen)
  std::uint64_t expired_streams = 0;  // dropped after limits.idle_timeout_s without a frame
  std::uint64_t refused_streams = 0;  // frames refused: one stream more than limits.max_streams
  std::uint64_t refused_expired = 0;  // frames refused: their stream's run had expired here
  std::uint64_t log_lines_held_back = 0;  // warning lines not printed (rate limit); counted above
  bool activated = false;  // a tracker was matched both ways at some point
};

class SolverNode {
 public:
  // With a configuration: finds the group (before any DDS entity), creates the participant, the
  // group's writers and reader, and announces the solver (active false). Without: creates the
  // participant and the cort/tracker_config reader; run() adopts. Throws std::invalid_argument
  // naming the groups when `group` is not one, std::runtime_error when DDS entities cannot be
  // created.
  explicit SolverNode(SolverNodeOptions options);
  ~SolverNode();
  SolverNode(const SolverNode&) = delete;
  SolverNode& operator=(const SolverNode&) = delete;

  // Throws std::invalid_argument when the adopted configuration has no such group, and
  // std::runtime_error when no configuration came within wait_config.
  void run();
  void stop() { stop_ = true; }
  const SolverSummary& summary() const { return summary_; }

 private:
  using TracksWriter = dds::Writer<msg::GroupTracks, msg::GroupTracksPubSubType>;
  using StatusWriter = dds::Writer<msg::SolverStatus, msg::SolverStatusPubSubType>;
  using StateWriter = dds::Writer<msg::GroupState, msg::GroupStatePubSubType>;
  using FramesReader = dds::Reader<msg::GroupFrame, msg::GroupFramePubSubType>;
  using ConfigReader = dds::Reader<msg::TrackerConfiguration, msg::TrackerConfigurationPubSubType>;

  // The configuration served and its group.
  struct Configuration {
    TrackerConfig tracker;  // mode applied
    std::uint64_t fingerprint = 0;
    std::string yaml;       // canonical: what a differing tracker's is compared with
    ClassGroup group;
  };
  static Configuration makeConfiguration(const config::CortConfig& config, const std::string& group);

  bool stopping() const;
  // Waits (bounded by wait_config) for a valid cort/tracker_config sample and adopts it.
  // False when stopped first.
  bool adopt();
  // The group's endpoints and the first (inactive) announcement, once the configuration is known.
  void startServing();
  // A tracker's configuration while serving: one error line per differing fingerprint.
  void check(const msg::TrackerConfiguration& message);
  // True when the frame was made with the served configuration; else counted (one line per fingerprint).
  bool accepts(const msg::GroupFrame& message);
  void announce(bool active);
  // Validates the batch as a whole (a batch with one bad frame is refused, counted), steps its
  // frames in order and answers them with one GroupTracks sample (more only past kMaxTracks).
  // `tracker`: the group-frames writer the message came from (a restarted tracker is another).
  void solve(const msg::GroupFrame& message, const dds::WriterId& tracker);
  // The stream's solver for the message's run: a fresh one for a new stream or a new run.
  // nullptr when the frame is refused (counted, logged): one stream more than the limit, or a
  // run that expired here.
  ClassSolver* solverOf(const msg::GroupFrame& message, const dds::WriterId& tracker);
  // A GroupFrame with end_of_stream: forgets the stream (when it is that tracker's).
  void endStream(const msg::GroupFrame& message, const dds::WriterId& tracker);
  // Forgets `stream`'s solver and unregisters its instance.
  void forget(const std::string& stream);
  // Drops the streams idle for limits.idle_timeout_s (checked a few times a timeout).
  void expireIdleStreams(std::chrono::steady_clock::time_point now);
  // cort/health's figures: frames solved; dropped and lost group frames; invalid: frames skipped
  // or refused (another configuration, beyond max_streams, an expired run) and samples refused
  // by their type. Read on the run() thread.
  dds::HealthFigures healthFigures() const;

  SolverNodeOptions options_;
  std::ostream& log_;
  std::atomic<bool> stop_{false};
  std::optional<Configuration> configuration_;  // none until adopted
  dds::Participant participant_;
  std::unique_ptr<ConfigReader> configs_;
  std::set<std::uint64_t> refused_configs_, refused_frames_;  // fingerprints reported
  std::unique_ptr<TracksWriter> tracks_;
  std::unique_ptr<StatusWriter> status_writer_;
  std::unique_ptr<StateWriter> states_;  // none when state_period is 0
  std::unique_ptr<FramesReader> frames_;
  msg::SolverStatus status_;
  struct StreamSolver {
    std::uint32_t run = 0;
    std::unique_ptr<ClassSolver> solver;
    std::chrono::steady_clock::time_point last_frame;
    dds::WriterId tracker;  // whose frames these are
    std::uint32_t since_state = 0;  // frames solved since its last published state
    std::chrono::steady_clock::time_point last_state{};
  };
  std::map<std::string, StreamSolver> solvers_;  // per stream
  std::vector<int> index_, local_;                                // reused per frame
  std::vector<TrackReport> reports_;                              // the answer's tracks, reused
  app::RecentNames expired_runs_;  // "<stream>\n<run>" of the runs expired here
  std::chrono::steady_clock::time_point next_expiry_check_{};
  app::RateLimitedLog warnings_;
  SolverSummary summary_;
  std::unique_ptr<dds::HealthPublisher> health_;  // cort/health, fed by run(); before the endpoints go
};

nlohmann::json toJson(const SolverSummary& summary);

}  // namespace cort::service
