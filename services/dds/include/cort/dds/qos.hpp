#pragma once
// The one place that names CORT's topics and chooses their QoS. Every tool and service uses
// these, so writers and readers always agree (mismatched QoS silently fails to match).
// services/dds/README.md has the same information as a table; keep both in step.
//
// The table is a set of policies, not whole QoS objects: an endpoint starts from the QoS that
// Fast DDS's XML profiles give it (FASTRTPS_DEFAULT_PROFILES_FILE, deploy/dds/), and
// EndpointQos::applyTo() overwrites exactly the policies listed in EndpointQos. Everything else
// (transports and locators live in the participant; here: publish mode, lifespan, deadline,
// data sharing, ownership, memory policies, max_blocking_time, the heartbeat of the topics that
// do not set one, ...) is the profile's.

#include <cstdint>
#include <string>

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/rtps/common/Time_t.h>

namespace eprosima::fastdds::dds {
class Publisher;
class Subscriber;
}  // namespace eprosima::fastdds::dds

namespace cort::dds {

namespace topic {
inline constexpr const char* kDetections = "cort/detections";
inline constexpr const char* kEmbeddings = "cort/embeddings";
// Lazy re-ID: the tracker's EmbeddingRequests to the re-ID service (docs/dds-interface.md).
inline constexpr const char* kEmbeddingRequests = "cort/embedding_requests";
inline constexpr const char* kTracks = "cort/tracks";
// cort-tracker --fixed-lag N: the tracks of frame t - N, refined with the N frames after it
// (cort/offline/fixed_lag_refiner.hpp); TrackFrame, every track reported, cort/tracks' QoS.
inline constexpr const char* kRefinedTracks = "cort/tracks/refined";
inline constexpr const char* kImages = "cort/images";
inline constexpr const char* kSolverStatus = "cort/solver_status";
// The tracker's effective configuration (TrackerConfiguration, keyed on `tracker`).
inline constexpr const char* kTrackerConfig = "cort/tracker_config";
// Every CORT process's health (Health, keyed on `process`; health.hpp).
inline constexpr const char* kHealth = "cort/health";
// A class group's traffic between the tracker and its remote solver.
std::string groupFrames(const std::string& group);  // "cort/group/<group>/frames"
std::string groupTracks(const std::string& group);  // "cort/group/<group>/tracks"
std::string groupState(const std::string& group);   // "cort/group/<group>/state" (group_state.hpp)
}  // namespace topic

// Sensor streams may choose: RELIABLE for offline replays and tests (no frame may be lost),
// BEST_EFFORT for live cameras where a late frame is worth less than the next one.
enum class Reliability { Reliable, BestEffort };

// History depths, per instance (= per stream, the key).
inline constexpr std::int32_t kDetectionsDepth = 256;  // 2 KB messages: ~35k msg/s at 256, 6k at 32
inline constexpr std::int32_t kTracksDepth = 1024;     // lets a recorder absorb a hiccup
inline constexpr std::int32_t kImagesDepth = 4;        // large; only the newest matter
inline constexpr std::int32_t kGroupDepth = 256;
inline constexpr std::int32_t kSolverStatusDepth = 1;
inline constexpr std::int32_t kTrackerConfigDepth = 1;  // only a tracker's current configuration matters
// Streams (instances of a keyed topic) an endpoint holds at once, unless its process is given
// another limit (--max-streams; EndpointQos::max_streams). A writer holds that many instances: a
// write that would register one more fails (Writer::failureOf says so). A reader's DDS instance
// table holds kReaderInstancesPerStream times as many: Fast DDS 2.9.1 frees a reader's instance
// only once it is NOT_ALIVE (every writer of it unregistered or disposed it, or lost liveliness:
// DataReaderHistory::find_key and check_and_remove_instance), so instances that live writers
// keep without ever unregistering them stay, and the slack keeps them from locking out new
// streams; the process's own limit (cort-tracker, cort-record, cort-solver) is what refuses a
// stream, by name. When the table is full all the same, Fast DDS drops the samples of new
// instances without a retry (StatefulReader: REJECTED_BY_INSTANCES_LIMIT is made irrelevant, so
// the writer sees them acknowledged): Reader::rejectedByInstanceLimit() counts them.
// Memory: a history holds at most depth samples per instance, so max_instances x depth in all
// (Fast DDS 2.9.1 requires max_samples >= max_instances x max_samples_per_instance). Samples
// pile up there only while a reader falls behind (KEEP_ALL back-pressure) or does not
// acknowledge (a KEEP_LAST writer keeps the last depth per stream); --max-streams bounds it.
inline constexpr std::int32_t kDefaultMaxStreams = 256;
inline constexpr std::int32_t kReaderInstancesPerStream = 4;
// RELIABLE writers of the per-frame topics (detections, embeddings, tracks, group frames and
// tracks) and of cort/tracker_config send a heartbeat this often instead of Fast DDS's 3 s: waitForAcknowledgments (the
// replay's flow control, a clean exit) returns only after the readers answered one, and a sample
// lost on UDP is repaired at the next one. Writer-side timing: it does not affect matching.
inline constexpr std::int32_t kHeartbeatPeriodMs = 5;
// Remote solvers are declared not alive this long after they stop asserting liveliness.
inline constexpr double kSolverLeaseSeconds = 0.5;
// A process's cort/health instance is declared not alive this long after its participant stops
// asserting liveliness (a killed or frozen process): longer than the solvers' 0.5 s, as health is
// for people and a loaded host should not make processes blink out.
inline constexpr double kHealthLeaseSeconds = 2.0;
// Processes a cort/health reader holds at once (its EndpointQos::max_streams; cort-status shows at
// most this many). A writer holds one instance: its own.
inline constexpr std::int32_t kMaxHealthProcesses = 256;

// The policies CORT forces on the writers and readers of one topic, always chosen together.
// applyTo() sets every one of them, whatever the profile said:
//   reliability kind, durability kind, history kind and depth, resource limits (max_instances from
//   max_streams, max_samples_per_instance, max_samples, allocated_samples), liveliness (kind, lease and the
//   writer's announcement period), and the writer's heartbeat period where `heartbeat` is set.
// The rest of the QoS is left as it came (from the profile).
struct EndpointQos {
  Reliability reliability = Reliability::Reliable;
  eprosima::fastdds::dds::DurabilityQosPolicyKind durability = eprosima::fastdds::dds::VOLATILE_DURABILITY_QOS;
  // KEEP_LAST keeps `depth` samples per stream; KEEP_ALL keeps all of them up to `depth` (the
  // resource limit), and a full history then refuses more (back-pressure, topic_io.hpp).
  eprosima::fastdds::dds::HistoryQosPolicyKind writer_history = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  eprosima::fastdds::dds::HistoryQosPolicyKind reader_history = eprosima::fastdds::dds::KEEP_LAST_HISTORY_QOS;
  std::int32_t depth = 1;
  // RELIABLE writers' heartbeat period; zero: not forced (the profile's, Fast DDS's 3 s by default).
  std::int32_t heartbeat_period_ms = 0;
  // AUTOMATIC liveliness with this lease on both sides (a writer must offer a lease no longer
  // than the reader requests, so both use the same); the writer announces at half the lease.
  eprosima::fastrtps::Duration_t liveliness_lease{TIME_T_INFINITE_SECONDS, TIME_T_INFINITE_NANOSECONDS};
  // Instances: a writer's max_instances; a reader's is kReaderInstancesPerStream times it (see
  // kDefaultMaxStreams). Not a matched policy: processes may differ.
  std::int32_t max_streams = kDefaultMaxStreams;

  // A copy with another stream limit (>= 1).
  EndpointQos withMaxStreams(std::int32_t streams) const;
  // A reader's max_instances: kReaderInstancesPerStream x max_streams, saturating.
  std::int32_t readerInstances() const;

  void applyTo(eprosima::fastdds::dds::DataWriterQos& qos) const;
  void applyTo(eprosima::fastdds::dds::DataReaderQos& qos) const;
  // True when a reader with these policies withholds acknowledgments instead of discarding
  // (RELIABLE + KEEP_ALL): see topic_io.hpp Reader.
  bool readerBackPressure() const;
};

// The QoS an endpoint of `topic` is created with: the XML data_writer (data_reader) profile
// named after the topic (profile_name="cort/images") when the loaded profiles have one, else the
// publisher's (subscriber's) default, which is the default XML profile's or Fast DDS's own;
// then `table` applied on top.
eprosima::fastdds::dds::DataWriterQos writerQos(const eprosima::fastdds::dds::Publisher& publisher,
                                                const std::string& topic, const EndpointQos& table);
eprosima::fastdds::dds::DataReaderQos readerQos(const eprosima::fastdds::dds::Subscriber& subscriber,
                                                const std::string& topic, const EndpointQos& table);

// cort/detections and cort/embeddings: VOLATILE; the writer KEEP_LAST 256 per stream; a RELIABLE
// reader KEEP_ALL up to 256 (back-pressure: a replay at full speed waits for the tracker).
EndpointQos detectionsQos(Reliability reliability = Reliability::Reliable);
EndpointQos embeddingsQos(Reliability reliability = Reliability::Reliable);
// cort/embedding_requests: as cort/detections, always RELIABLE: a lost request costs the frame
// its stage 2 (the tracker waits for the answer until --reid-wait-ms).
EndpointQos embeddingRequestsQos();
// What a cort/tracks writer does when a RELIABLE reader falls a whole history (1024 frames per
// stream) behind. LosesOldest (the real-time default): that reader misses the oldest frames and
// the tracker never waits for anyone. BlocksWriter (cort-tracker --lossless, for recording a
// replay at full speed): write() waits for the slowest reader, so back-pressure runs from the
// recorder through the tracker to cort-replay and no frame is lost anywhere.
enum class SlowReader { LosesOldest, BlocksWriter };
// cort/tracks: RELIABLE, VOLATILE (a late joiner must not get a flood of old frames); the writer
// keeps the last 1024 frames per stream (or all, up to that, with BlocksWriter); the reader
// KEEP_ALL up to 1024, so a reader that falls behind withholds acknowledgments instead of
// discarding what it has (topic_io.hpp Reader: back-pressure).
EndpointQos tracksQos(SlowReader slow_reader = SlowReader::LosesOldest);
// cort/images: KEEP_LAST 4, VOLATILE, BEST_EFFORT by default; RELIABLE readers keep all, and the
// writer beats at kHeartbeatPeriodMs, as the sensor topics.
EndpointQos imagesQos(Reliability reliability = Reliability::BestEffort);
// cort/solver_status: RELIABLE + TRANSIENT_LOCAL (TRANSIENT_LOCAL needs RELIABLE: a late
// BEST_EFFORT reader gets nothing), KEEP_LAST 1, LIVELINESS AUTOMATIC with a 0.5 s lease.
EndpointQos solverStatusQos();
// cort/tracker_config: RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1 per tracker (the key): a solver or
// recorder that starts after the tracker still gets its configuration. Liveliness as the
// per-frame topics (infinite). The writer heartbeats every kHeartbeatPeriodMs, so a late reader
// that missed the first send is repaired at once, not 3 s later.
EndpointQos trackerConfigQos();
// cort/health: RELIABLE (the last STOPPING sample and the unregistration must arrive; KEEP_LAST
// never makes the writer wait), VOLATILE (a late reader waits one period), KEEP_LAST 1 per
// process, LIVELINESS AUTOMATIC with a kHealthLeaseSeconds lease; the reader holds
// kMaxHealthProcesses processes (x kReaderInstancesPerStream instances), a writer its own one.
EndpointQos healthQos();
// cort/group/<group>/frames and .../tracks: RELIABLE, KEEP_LAST 256, VOLATILE. A lost group
// frame would desynchronise the remote solver's tracks, hence RELIABLE.
EndpointQos groupQos();
// cort/group/<group>/state: RELIABLE + TRANSIENT_LOCAL, KEEP_LAST 1 per stream (only a stream's
// newest state matters; a tracker that matches late still gets it), heartbeat every
// kHeartbeatPeriodMs (a state lost on UDP is repaired before the solver's next one).
EndpointQos groupStateQos();

}  // namespace cort::dds
