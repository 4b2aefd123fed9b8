// Writes the seed corpora of the message targets: serialized payloads (encapsulation + CDR, what
// a DataWriter sends) of the messages CORT's own processes publish, made from the demo sample
// the way cort-replay, cort-tracker and cort-solver make them. Generated at fuzz time (tools/fuzz.sh)
// instead of committed, so they follow the IDL.
//
//   make_message_seeds SAMPLE_DIR OUT_DIR      SAMPLE_DIR: deploy/samples/synthetic
// writes OUT_DIR/msg_<type>_fuzz/<name>, one folder per target.

#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/group_state.hpp"
#include "cort/dds/tracker_configuration.hpp"
#include "cort/io/formats.hpp"
#include "cort/tracker/class_solver.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"

namespace fs = std::filesystem;
using namespace cort;

namespace {

fs::path out_dir;

template <typename PubSubType, typename Message>
std::string serialize(const Message& message) {
  PubSubType type;
  Message copy = message;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) throw std::runtime_error("serialize failed");
  return std::string(reinterpret_cast<const char*>(payload.data), payload.length);
}

void writeSeed(const std::string& target, const std::string& name, const std::string& bytes) {
  const fs::path dir = out_dir / target;
  fs::create_directories(dir);
  std::ofstream(dir / name, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// The embedding target's layout: the DetectionFrame payload's length (2 bytes, little-endian),
// that payload, then the EmbeddingFrame's.
std::string withLength(const std::string& first, const std::string& second) {
  const std::size_t n = first.size();
  if (n > 0xffff) throw std::runtime_error("DetectionFrame seed too long");
  return std::string{static_cast<char>(n & 0xff), static_cast<char>(n >> 8)} + first + second;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s SAMPLE_DIR OUT_DIR\n", argv[0]);
    return 2;
  }
  const fs::path sample = argv[1];
  out_dir = argv[2];
  try {
    const config::CortConfig synthetic = config::loadConfigOrPreset("synthetic");
    const ClassNames classes(synthetic.tracker.classes);
    io::DetectionSequence sequence = io::readKittiDetections((sample / "detections.txt").string(), classes);
    io::readEmbeddings((sample / "embeddings.csv").string(), sequence);

    TrackerConfig tracker_config = synthetic.tracker;
    tracker_config.threads = 1;
    Tracker tracker(tracker_config);
    const OutputParams& output = synthetic.tracker.output;
    const std::string stream = "cam0";
    std::vector<msg::GroupFrame> batch_frames;   // per group: the frames so far, one batch
    std::vector<msg::GroupTracks> batch_tracks;  // and their answers
    std::vector<std::unique_ptr<ClassSolver>> group_solvers;  // per group, as a cort-solver steps it
    // A few frames only: seeds stay small, and the fuzzer mutates from there.
    for (std::size_t i = 0; i < 6 && i < sequence.frames.size(); ++i) {
      const Frame& frame = sequence.frames[i];
      const std::string n = std::to_string(frame.number);
      dds::StreamInfo info{stream, 1'000'000'000 + static_cast<std::int64_t>(i) * 100'000'000, 1242, 375};
      msg::DetectionFrame detections = dds::toDetectionsMessage(frame, info);
      detections.frame_rate(10.0f);
      detections.class_names(synthetic.tracker.classes);
      const std::string detections_bytes = serialize<msg::DetectionFramePubSubType>(detections);
      writeSeed("msg_detection_frame_fuzz", "frame" + n, detections_bytes);
      const msg::EmbeddingFrame embeddings = dds::toEmbeddingsMessage(frame, stream, "synthetic");
      writeSeed("msg_embedding_frame_fuzz", "frame" + n,
                withLength(detections_bytes, serialize<msg::EmbeddingFramePubSubType>(embeddings)));

      const FrameResult& result = tracker.step(frame);
      msg::TrackFrame tracks = dds::toTracksMessage(result, stream, info.stamp_ns, !frame.hasEmbeddings(), output);
      tracks.config_fingerprint(dds::pipelineFingerprint(synthetic.tracker, synthetic.mode));
      writeSeed("msg_track_frame_fuzz", "frame" + n, serialize<msg::TrackFramePubSubType>(tracks));

      // Each class group's share of the frame, as the tracker sends it to a remote solver, and
      // an answer made of that group's tracks.
      for (std::size_t g = 0; g < tracker.groups().groups().size(); ++g) {
        const ClassGroup& group = tracker.groups().group(g);
        std::vector<int> indices;
        for (std::size_t d = 0; d < frame.detections.size(); ++d)
          if (tracker.groups().groupOf(frame.detections[d].class_id) == static_cast<int>(g)) indices.push_back(static_cast<int>(d));
        msg::GroupFrame group_frame = dds::toGroupFrameMessage(frame, indices, stream, group.name);
        writeSeed("msg_group_frame_fuzz", "frame" + n + "-" + group.name,
                  serialize<msg::GroupFramePubSubType>(group_frame));
        // The group's state after the frame (cort/group/<g>/state), and the next frame handed
        // back with it (GroupFrame.resume).
        if (group_solvers.size() <= g) group_solvers.resize(g + 1);
        if (!group_solvers[g]) group_solvers[g] = std::make_unique<ClassSolver>(group, groupConfig(tracker_config, group));
        if (i > 0) {
          msg::GroupFrame resumed = group_frame;
          resumed.resume().push_back(dds::toGroupStateMessage(group_solvers[g]->snapshot(), stream, 0, group.name, 0));
          writeSeed("msg_group_frame_fuzz", "resume" + n + "-" + group.name, serialize<msg::GroupFramePubSubType>(resumed));
        }
        std::vector<int> local;
        const Frame sub = dds::toGroupFrame(group_frame.frames().front(), &local);
        local.resize(sub.detections.size());
        for (std::size_t k = 0; k < local.size(); ++k) local[k] = static_cast<int>(k);
        (void)group_solvers[g]->step(sub, local);
        writeSeed("msg_group_state_fuzz", "frame" + n + "-" + group.name,
                  serialize<msg::GroupStatePubSubType>(
                      dds::toGroupStateMessage(group_solvers[g]->snapshot(), stream, 0, group.name, 0)));
        std::vector<TrackReport> reports;
        for (const TrackReport& r : result.tracks)
          if (tracker.groups().groupOf(r.class_id) == static_cast<int>(g)) reports.push_back(r);
        const msg::GroupTracks group_tracks =
            dds::toGroupTracksMessage(reports, result.timings, stream, group.name, frame.number);
        writeSeed("msg_group_tracks_fuzz", "frame" + n + "-" + group.name,
                  serialize<msg::GroupTracksPubSubType>(group_tracks));
        // Batches, as they form at full speed: every frame so far of the group in one sample.
        if (batch_frames.size() <= g) {
          batch_frames.resize(g + 1);
          batch_tracks.resize(g + 1);
        }
        batch_frames[g].stream(stream);
        batch_frames[g].group(group.name);
        batch_frames[g].frames().push_back(group_frame.frames().front());
        batch_tracks[g].stream(stream);
        batch_tracks[g].group(group.name);
        batch_tracks[g].frames().push_back(group_tracks.frames().front());
        if (batch_frames[g].frames().size() > 1) {
          writeSeed("msg_group_frame_fuzz", "batch" + n + "-" + group.name,
                    serialize<msg::GroupFramePubSubType>(batch_frames[g]));
          writeSeed("msg_group_tracks_fuzz", "batch" + n + "-" + group.name,
                    serialize<msg::GroupTracksPubSubType>(batch_tracks[g]));
        }
      }
    }
    msg::DetectionFrame end;
    end.stream(stream);
    end.frame(6);
    end.end_of_stream(true);
    writeSeed("msg_detection_frame_fuzz", "end_of_stream", serialize<msg::DetectionFramePubSubType>(end));

    for (const char* preset : {"synthetic", "kitti", "mot", "default"}) {
      const config::CortConfig c = config::loadConfigOrPreset(preset);
      for (TrackerMode mode : {TrackerMode::Cort, TrackerMode::Monolithic}) {
        const config::CortConfig pipeline = dds::pipelineConfig(c.tracker, mode);
        const msg::TrackerConfiguration m = dds::toConfigurationMessage(pipeline, "host:1234");
        writeSeed("msg_tracker_configuration_fuzz", std::string(preset) + "-" + toString(mode),
                  serialize<msg::TrackerConfigurationPubSubType>(m));
      }
    }

    msg::SolverStatus status;
    status.solver_id("host:1234:Car");
    status.group("Car");
    status.host("host");
    status.config_fingerprint(0x0123456789abcdefULL);
    status.frames_solved(42);
    status.active(true);
    writeSeed("msg_solver_status_fuzz", "active", serialize<msg::SolverStatusPubSubType>(status));

    // A lazy tracker's request for detections 0, 2 and 5 of a frame of 8 (the first byte).
    writeSeed("msg_embedding_request_fuzz", "three-of-eight",
              std::string(1, '\x08') +
                  serialize<msg::EmbeddingRequestPubSubType>(dds::toEmbeddingRequest("cam", 7, {0, 2, 5})));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_message_seeds: %s\n", e.what());
    return 1;
  }
  return 0;
}
