#include "offline_run.hpp"

#include <algorithm>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cort/offline/fixed_lag_refiner.hpp"
#include "cort/offline/offline_track_buffer.hpp"
#include "cort/tracker/lazy_reid.hpp"
#include "cort/tracker/tracker.hpp"

namespace fs = std::filesystem;

namespace cort::tools {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

void printRow(std::FILE* out, const char* sequence, const char* mode, std::uint64_t frames, std::uint64_t dets,
              std::uint64_t tracks, double us, double match_us) {
  std::fprintf(out, "%-16s %-11s %7llu %8llu %7llu %10.2f %10.2f %10.0f", sequence, mode,
               static_cast<unsigned long long>(frames), static_cast<unsigned long long>(dets),
               static_cast<unsigned long long>(tracks), us, match_us, us > 0 ? 1e6 / us : 0.0);
}

}  // namespace

OfflineRun::OfflineRun(OfflineRunOptions options) : options_(std::move(options)) {
  summary_.input = options_.input;
  summary_.threads = resolveThreadCount(options_.config.config.tracker.threads);
  summary_.repeat = options_.repeat;
}

OfflineRun::Timing OfflineRun::trackSequence(const TrackerConfig& config, const app::SequenceInput& input,
                                             app::SequenceStream& seq, app::ResultFile* out,
                                             SequenceRun& stats, app::ProgressBar& bar, std::size_t bar_base) {
  Tracker tracker(config);
  // Offline refinement writes each frame once no track can change it any more (a few frames on).
  const bool offline = out != nullptr && config.offline.enabled() && !options_.fixed_lag;
  OfflineTrackBuffer buffer(config.offline, config.output);
  // --fixed-lag: each frame refined with the lag's frames after it (written with that delay).
  std::optional<FixedLagRefiner> lagged;
  if (out != nullptr && options_.fixed_lag) lagged.emplace(config.offline, config.output, *options_.fixed_lag);
  Timing t;
  const bool lazy = config.reid.mode == ReidMode::Lazy;
  Frame lazy_frame;  // lazy: the frame with only the asked-for embedding rows present
  std::uint64_t embeddings = 0;
  seq.rewind();
  const Frame* next = nullptr;
  for (std::size_t f = 0; !stop_ && (next = seq.next()) != nullptr; ++f) {
    const Frame& frame = *next;
    const FrameResult* stepped = nullptr;
    try {
      if (lazy) {
        lazy_frame = frame;
        std::size_t used = 0;
        stepped = &stepLazily(tracker, lazy_frame, config.reid.refresh_period, &used);
        embeddings += used;
      } else {
        stepped = &tracker.step(frame);
        if (frame.hasEmbeddings()) embeddings += frame.detections.size();
      }
    } catch (const FrameRefused& e) {
      // The readers refuse bad rows at their line; what is left (a frame over limits.*) is a frame
      // of this file: "FILE: frame 2: 100000 detections, more than limits.max_detections (4096)".
      throw io::ParseError(input.path, 0, e.what());
    }
    const FrameResult& result = *stepped;
    t.total_us += result.total_us;
    t.match_us += result.match_wall_us;
    stats.max_us = std::max(stats.max_us, result.total_us);
    if (lagged) {
      for (const auto& [number, rows] : lagged->add(result)) out->writeRows(number, rows, lagged->reportedTracks());
    } else if (offline) {
      buffer.add(result);
      for (const auto& [number, rows] : buffer.take()) out->writeRows(number, rows, buffer.reportedTracks());
    } else if (out != nullptr) {
      out->writeFrame(frame.number, result.tracks);
    }
    if ((f & 63) == 0) bar.update(bar_base + f * 1000 / std::max<std::size_t>(1, seq.frameCount()), input.name);
  }
  if (lagged) {
    for (const auto& [number, rows] : lagged->finish()) out->writeRows(number, rows, lagged->reportedTracks());
  } else if (offline) {
    for (const auto& [number, rows] : buffer.finish()) out->writeRows(number, rows, buffer.reportedTracks());
  }
  stats.embeddings = embeddings;
  return t;
}

void OfflineRun::run() {
  const app::EffectiveConfig& cfg = options_.config;
  const std::size_t n_modes = cfg.modes.size();
  const bool progress = options_.progress;
  const bool single_file = options_.sequences.size() == 1 && n_modes == 1 && !fs::is_directory(options_.output) &&
                           fs::path(options_.output).has_extension();
  const fs::path out_root(options_.output);
  summary_.output = single_file ? out_root.string() : out_root.string() + "/";

  const TrackerConfig& base = cfg.config.tracker;
  const ClassNames classes(base.classes);
  if (progress) {
    std::string modes;
    for (const auto& m : cfg.mode_names) modes += (modes.empty() ? "" : ",") + m;
    std::cerr << "cort-track: " << options_.sequences.size() << " sequence(s), "
              << app::toString(options_.sequences.front().format) << " input, modes " << modes << ", groups "
              << makeClassGroups(base, classes).describe() << ", threads " << summary_.threads << "\n";
  }
  // One writer per mode: OUT/<sequence>.txt, or OUT/<mode>/<sequence>.txt when comparing modes.
  std::vector<app::ResultWriter> writers;
  for (std::size_t m = 0; m < n_modes; ++m)
    writers.emplace_back(n_modes > 1 ? out_root / cfg.mode_names[m] : out_root, options_.format, classes, base.output);

  app::ProgressBar bar(options_.sequences.size() * n_modes * 1000, progress);
  if (progress) {
    std::printf("%-16s %-11s %7s %8s %7s %10s %10s %10s\n", "sequence", "mode", "frames", "dets", "tracks",
                "us/frame", "match us", "frames/s");
  }
  std::size_t step_index = 0;
  for (const auto& in : options_.sequences) {
    if (stop_) break;
    bar.update(step_index * n_modes * 1000, in.name + " (reading)");
    // Checked whole here (a bad file writes nothing), then read frame by frame per run.
    app::SequenceStream seq(in, classes);
    const std::uint64_t dets = seq.detectionCount();
    if (!seq.streamed() && in.format != app::InputFormat::PointRcnn && progress) {
      bar.clear();
      std::cerr << "cort-track: " << in.name << ": rows not sorted by frame: read whole, not streamed\n";
    }

    std::vector<std::vector<double>> us(n_modes), match(n_modes);
    std::vector<SequenceRun> stats(n_modes);
    // Repeats alternate between modes so that both see the same machine noise.
    for (int r = 0; r < options_.repeat && !stop_; ++r) {
      for (std::size_t m = 0; m < n_modes; ++m) {
        SequenceRun& s = stats[m];
        app::ResultFile* file = nullptr;
        if (r == 0) {
          s.sequence = in.name;
          s.mode = cfg.mode_names[m];
          s.frames = seq.frameCount();
          s.detections = dets;
          file = &writers[m].file(in.name, single_file ? out_root : fs::path());
          s.output = file->path();
        }
        const Timing t = trackSequence(cfg.tracker(cfg.modes[m]), in, seq, file, s, bar, (step_index * n_modes + m) * 1000);
        if (file != nullptr) {
          file->close();
          s.tracks = file->tracks();
          s.rows = file->rows();
        }
        const double n = std::max<double>(1.0, static_cast<double>(seq.frameCount()));
        us[m].push_back(t.total_us / n);
        match[m].push_back(t.match_us / n);
      }
    }
    for (std::size_t m = 0; m < n_modes; ++m) {
      stats[m].us_per_frame = median(us[m]);
      stats[m].match_us_per_frame = median(match[m]);
      if (progress) {
        bar.clear();
        const SequenceRun& s = stats[m];
        printRow(stdout, s.sequence.c_str(), s.mode.c_str(), s.frames, s.detections, s.tracks, s.us_per_frame,
                 s.match_us_per_frame);
        std::printf("\n");
        std::fflush(stdout);
      }
      summary_.sequences.push_back(stats[m]);
    }
    ++step_index;
  }
  bar.clear();
  summary_.stopped = stop_;

  // Totals per mode: frame-weighted time, so long sequences count for what they are.
  double first_us = 0.0;
  for (std::size_t m = 0; m < n_modes; ++m) {
    ModeTotals t;
    t.mode = cfg.mode_names[m];
    double weighted = 0.0, weighted_match = 0.0;
    for (const auto& s : summary_.sequences) {
      if (s.mode != t.mode) continue;
      t.frames += s.frames;
      t.detections += s.detections;
      t.tracks += s.tracks;
      t.rows += s.rows;
      t.embeddings += s.embeddings;
      weighted += s.us_per_frame * static_cast<double>(s.frames);
      weighted_match += s.match_us_per_frame * static_cast<double>(s.frames);
    }
    t.us_per_frame = t.frames ? weighted / static_cast<double>(t.frames) : 0.0;
    t.match_us_per_frame = t.frames ? weighted_match / static_cast<double>(t.frames) : 0.0;
    t.frames_per_second = t.us_per_frame > 0 ? 1e6 / t.us_per_frame : 0.0;
    if (m == 0) first_us = t.us_per_frame;
    t.time_ratio_to_first_mode = first_us > 0 ? t.us_per_frame / first_us : 0.0;
    summary_.modes.push_back(t);
  }
}

void printTotals(const OfflineRunSummary& summary, std::FILE* out) {
  for (std::size_t m = 0; m < summary.modes.size(); ++m) {
    const ModeTotals& t = summary.modes[m];
    printRow(out, "TOTAL", t.mode.c_str(), t.frames, t.detections, t.tracks, t.us_per_frame, t.match_us_per_frame);
    if (m > 0 && summary.modes[0].us_per_frame > 0)
      std::fprintf(out, "   (%.2fx the time of %s)", t.time_ratio_to_first_mode, summary.modes[0].mode.c_str());
    std::fprintf(out, "\n");
  }
}

namespace {
double perFrame(std::uint64_t n, std::uint64_t frames) {
  return frames ? static_cast<double>(n) / static_cast<double>(frames) : 0.0;
}
}  // namespace

nlohmann::json toJson(const OfflineRunSummary& summary) {
  nlohmann::json j{{"input", summary.input}, {"threads", summary.threads}, {"repeat", summary.repeat},
                   {"output", summary.output}, {"stopped", summary.stopped},
                   {"sequences", nlohmann::json::array()}, {"modes", nlohmann::json::array()}};
  for (const auto& t : summary.modes)
    for (const auto& s : summary.sequences)
      if (s.mode == t.mode)
        j["sequences"].push_back({{"sequence", s.sequence}, {"mode", s.mode}, {"frames", s.frames},
                              {"detections", s.detections}, {"tracks", s.tracks}, {"rows", s.rows},
                              {"embeddings", s.embeddings}, {"embeddings_per_frame", perFrame(s.embeddings, s.frames)},
                              {"us_per_frame", s.us_per_frame}, {"match_us_per_frame", s.match_us_per_frame},
                              {"max_us", s.max_us}, {"output", s.output}});
  for (const auto& t : summary.modes)
    j["modes"].push_back({{"mode", t.mode}, {"frames", t.frames}, {"detections", t.detections}, {"tracks", t.tracks},
                          {"rows", t.rows}, {"embeddings", t.embeddings},
                          {"embeddings_per_frame", perFrame(t.embeddings, t.frames)}, {"us_per_frame", t.us_per_frame},
                          {"match_us_per_frame", t.match_us_per_frame}, {"frames_per_second", t.frames_per_second},
                          {"time_ratio_to_first_mode", t.time_ratio_to_first_mode}});
  return j;
}

}  // namespace cort::tools
