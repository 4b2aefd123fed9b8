#include "tracker_summary_report.hpp"

#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"

namespace cort::service {

nlohmann::json toJson(const TrackerNodeSummary& s) {
  return {{"config_fingerprint", config::formatFingerprint(s.config_fingerprint)},
          {"frames", s.frames},
          {"streams", s.streams},
          {"runs", s.runs},
          {"runs_ended_end_of_stream", s.runs_ended_end_of_stream},
          {"runs_ended_restart", s.runs_ended_restart},
          {"runs_ended_jump", s.runs_ended_jump},
          {"runs_ended_idle", s.runs_ended_idle},
          {"expired_streams", s.expired_streams},
          {"max_streams", s.max_streams},
          {"streams_open", s.streams_open},
          {"streams_peak", s.streams_peak},
          {"refused_frames", s.refused_frames},
          {"refused_streams", s.refused_streams},
          {"dds_rejected", s.dds_rejected},
          {"duplicate_frames", s.duplicate_frames},
          {"frame_jumps", s.frame_jumps},
          {"log_lines_held_back", s.log_lines_held_back},
          {"tracks", s.tracks},
          {"iou_only_late", s.iou_only_late},
          {"iou_only_overflow", s.iou_only_overflow},
          {"iou_only_skipped", s.iou_only_skipped},
          {"iou_only_run_end", s.iou_only_run_end},
          {"invalid_frames", s.invalid_frames},
          {"class_table_mismatches", s.class_table_mismatches},
          {"invalid_embeddings", s.invalid_embeddings},
          {"stale_embeddings", s.stale_embeddings},
          {"mismatched_embeddings", s.mismatched_embeddings},
          {"dropped", s.dropped},
          {"lost", s.lost},
          {"refused_samples", s.refused_samples},
          {"invalid_statuses", s.invalid_statuses},
          {"publish_failures", s.publish_failures},
          {"step_mean_us", s.step_mean_us},
          {"step_p99_us", s.step_p99_us},
          {"step_max_us", s.step_max_us},
          {"step_p50_us", s.step_p50_us},
          {"lazy_reid", s.lazy_reid},
          {"reid_frames", s.reid_frames},
          {"reid_requests", s.reid_requests},
          {"reid_requested", s.reid_requested},
          {"reid_timeouts", s.reid_timeouts},
          {"reid_mismatched", s.reid_mismatched},
          {"reid_stale_answers", s.reid_stale_answers},
          {"reid_wait_p50_us", s.reid_wait_p50_us},
          {"reid_wait_p99_us", s.reid_wait_p99_us},
          {"remote_frames", s.remote_frames},
          {"failovers", s.failovers},
          {"handbacks", s.handbacks},
          {"state_recoveries", s.state_recoveries},
          {"state_losses", s.state_losses},
          {"refused_states", s.refused_states},
          {"refused_answers", s.refused_answers},
          {"pipeline_peak", s.pipeline_peak},
          {"failover_in_flight", s.failover_in_flight}};
}

void printSummary(const TrackerNodeSummary& s, bool remote_groups, std::FILE* out) {
  const auto line = [out](const char* key, unsigned long long value) { std::fprintf(out, "%s %llu\n", key, value); };
  line("frames", s.frames);
  line("streams", s.streams);
  line("runs", s.runs);
  line("runs_ended_end_of_stream", s.runs_ended_end_of_stream);
  line("runs_ended_restart", s.runs_ended_restart);
  line("runs_ended_jump", s.runs_ended_jump);
  line("runs_ended_idle", s.runs_ended_idle);
  line("streams_peak", s.streams_peak);
  line("tracks", s.tracks);
  line("iou_only_late", s.iou_only_late);
  line("iou_only_overflow", s.iou_only_overflow);
  line("iou_only_skipped", s.iou_only_skipped);
  line("invalid_frames", s.invalid_frames);
  line("class_table_mismatches", s.class_table_mismatches);
  line("refused_frames", s.refused_frames);
  line("refused_streams", s.refused_streams);
  line("dds_rejected", s.dds_rejected);
  line("duplicate_frames", s.duplicate_frames);
  line("frame_jumps", s.frame_jumps);
  line("invalid_embeddings", s.invalid_embeddings);
  line("stale_embeddings", s.stale_embeddings + s.mismatched_embeddings);
  line("dropped", s.dropped + s.publish_failures);
  line("lost", s.lost);
  line("refused_samples", s.refused_samples);
  std::fprintf(out, "step_mean_us %.2f\nstep_p99_us %.2f\n", s.step_mean_us, s.step_p99_us);
  if (s.lazy_reid) {
    line("reid_requests", s.reid_requests);
    line("reid_requested", s.reid_requested);
    line("reid_timeouts", s.reid_timeouts);
    line("reid_mismatched", s.reid_mismatched);
    line("reid_stale_answers", s.reid_stale_answers);
    std::fprintf(out, "reid_wait_p50_us %.2f\nreid_wait_p99_us %.2f\n", s.reid_wait_p50_us, s.reid_wait_p99_us);
  }
  if (remote_groups) {
    line("remote_frames", s.remote_frames);
    line("failovers", s.failovers);
    line("handbacks", s.handbacks);
    line("state_recoveries", s.state_recoveries);
    line("state_losses", s.state_losses);
    line("refused_states", s.refused_states);
    line("refused_answers", s.refused_answers);
    line("pipeline_peak", s.pipeline_peak);
    line("invalid_statuses", s.invalid_statuses);
  }
  std::fflush(out);
}

}  // namespace cort::service
