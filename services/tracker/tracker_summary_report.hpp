#pragma once
// How cort-tracker reports a TrackerNodeSummary: "key value" lines on stdout for people (and
// tools/demo.sh), and the --stats JSON that tests and tools/bench-pipeline.sh read. The JSON has
// every field of the summary under its own name (config_fingerprint as 16 hex digits); the lines
// merge a few and leave the fingerprint to the start-up line (see printSummary).

#include <cstdio>

#include <nlohmann/json_fwd.hpp>

#include "tracker_node.hpp"

namespace cort::service {

nlohmann::json toJson(const TrackerNodeSummary& summary);

// frames, streams, runs, runs_ended_end_of_stream, runs_ended_restart, runs_ended_jump,
// runs_ended_idle, streams_peak, tracks, iou_only_late, iou_only_overflow, iou_only_skipped,
// invalid_frames, class_table_mismatches, refused_frames, refused_streams, dds_rejected,
// duplicate_frames, frame_jumps, invalid_embeddings,
// stale_embeddings (stale + mismatched), dropped (dropped + publish failures), lost,
// step_mean_us, step_p99_us and, with remote groups, remote_frames, failovers, handbacks,
// state_recoveries, state_losses, refused_states.
void printSummary(const TrackerNodeSummary& summary, bool remote_groups, std::FILE* out);

}  // namespace cort::service
