// cort-track: the offline tracker. Reads detection sequences, runs the CORT core on them and
// writes MOTChallenge or KITTI result files, reporting frames, tracks and time per frame.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "cort/offline/offline_track_buffer.hpp"
#include "cort/tracker/tracker.hpp"
#include "cort/app/progress_bar.hpp"
#include "cort/app/sequence_source.hpp"

namespace fs = std::filesystem;
using namespace cort;
using cort::app::InputFormat;
using cort::app::ProgressBar;

namespace {

constexpr const char* kDescription = R"(cort-track: Class-Oriented Real-time Tracking, offline.

Tracks every sequence of INPUT and writes one result file per sequence.

INPUT layouts (--format auto tells them apart):
  kitti      a KITTI tracking label_02-layout file with an 18th column, the score
             (frame id type trunc occl alpha x1 y1 x2 y2 h w l x y z ry score), or a folder of
             such <sequence>.txt files
  mot        a MOTChallenge det.txt, a sequence folder holding det/det.txt (and seqinfo.ini for
             the length), or a folder of sequence folders (those without det/ are skipped)
  pointrcnn  a root holding Pedestrian/ Car/ Cyclist/ with <sequence>.txt in each (the public
             PointRCNN KITTI detections; logit scores are mapped by 1 / (1 + exp(-logit)))

Embeddings (optional, enable stage 2): a CSV of frame,index,v0..vD-1 rows, or a folder of
<sequence>.csv files. Without them the tracker runs IoU-only.

A sequence is named after its file (0000.txt -> 0000), its MOT folder, or, for a file called
detections.txt, its folder.

Output: --output FILE for one sequence, otherwise a folder of <sequence>.txt (with a
subfolder per mode when several modes are compared).

Configuration: --config takes a YAML file or a preset name (default, kitti, mot); without it
the preset matching the input format is used. deploy/config/README.md documents every key.

Exit status: 0 on success, 1 on bad input or configuration, 2 on bad command-line options.)";

struct ModeRun {
  TrackerMode mode;
  std::string label;
};

struct SequenceStats {
  std::string sequence;
  std::string mode;
  std::size_t frames = 0;
  std::size_t detections = 0;
  std::size_t tracks = 0;        // distinct reported ids
  std::size_t result_rows = 0;
  double us_per_frame = 0.0;     // median over repeats of the mean Tracker::step time
  double match_us_per_frame = 0.0;
  double max_us = 0.0;
  std::string output;
};

config::CortConfig loadConfiguration(const std::string& name_or_path, InputFormat format,
                                     const std::vector<std::string>& overrides) {
  std::string chosen = name_or_path;
  if (chosen.empty()) chosen = format == InputFormat::Mot ? "mot" : "kitti";
  return config::loadConfigOrPreset(chosen, overrides);
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// Runs one sequence once; writes results only when `out` is given.
void trackSequence(const TrackerConfig& config, const io::DetectionSequence& seq, bool mot_output,
                   std::ostream* out, SequenceStats& stats, double& total_us, double& match_us,
                   ProgressBar& bar, std::size_t bar_base) {
  Tracker tracker(config);
  std::vector<TrackReport> reported;
  std::vector<char> seen;
  const auto write = [&](std::int64_t frame, const std::vector<TrackReport>& rows) {
    for (const TrackReport& t : rows) {
      if (seen.size() <= t.id) seen.resize(t.id + 1, 0);
      if (!seen[t.id]) {
        seen[t.id] = 1;
        ++stats.tracks;
      }
    }
    stats.result_rows += rows.size();
    if (mot_output) {
      io::writeMotResults(*out, frame, rows);
    } else {
      io::writeKittiResults(*out, frame, rows, tracker.classes());
    }
  };
  // Offline refinement needs the whole sequence before it can write anything.
  const bool offline = out != nullptr && config.offline.enabled();
  OfflineTrackBuffer buffer(config.offline, config.output);
  total_us = 0.0;
  match_us = 0.0;
  for (std::size_t f = 0; f < seq.frames.size(); ++f) {
    const Frame& frame = seq.frames[f];
    const FrameResult& result = tracker.step(frame);
    total_us += result.total_us;
    match_us += result.match_wall_us;
    stats.max_us = std::max(stats.max_us, result.total_us);
    if (offline) {
      buffer.add(result);
    } else if (out != nullptr) {
      reported.clear();
      for (const TrackReport& t : result.tracks) {
        if (isReported(t, config.output)) reported.push_back(t);
      }
      write(frame.number, reported);
    }
    if ((f & 63) == 0) bar.update(bar_base + f * 1000 / std::max<std::size_t>(1, seq.frames.size()), seq.name);
  }
  if (offline) {
    for (const auto& [frame, rows] : buffer.finish()) write(frame, rows);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-track"};
  app.get_formatter()->column_width(34);
  std::string input, format_name = "auto", config_name, groups, modes_arg = "cort", output,
                     output_format, embeddings, json_path, sequences_arg;
  std::vector<std::string> overrides;
  int threads = -1;
  int repeat = 1;
  bool quiet = false, print_config = false;

  app.add_option("input", input, "Detections: a file, a sequence folder or a folder of sequences")->required();
  app.add_option("--format", format_name, "Input layout: auto, kitti, mot, pointrcnn")->capture_default_str();
  app.add_option("-c,--config", config_name, "YAML file or preset name (default: kitti, or mot for MOT input)");
  app.add_option("--set", overrides, "Override a configuration key, e.g. --set track.out_patience=20 (repeatable)")
      ->type_name("KEY=VALUE")->allow_extra_args(false)->take_all();
  app.add_option("-e,--embeddings", embeddings, "Embeddings CSV, or a folder of <sequence>.csv");
  app.add_option("-o,--output", output, "Result file (one sequence) or folder (default: out/cort-track)");
  app.add_option("--output-format", output_format, "mot or kitti (default: mot for MOT input, else kitti)");
  app.add_option("-t,--threads", threads, "Worker threads; 0 = one per core (default: config `threads`)");
  app.add_option("-g,--groups", groups, "Class groups: per-class, all, or e.g. 'Car+Van+Truck,Pedestrian'");
  app.add_option("-m,--mode", modes_arg,
                 "cort, monolithic or iou-only (default: the configuration's `mode`); a comma list "
                 "(cort,monolithic) compares them side by side");
  app.add_option("-s,--sequences", sequences_arg, "Only these sequences (comma list)");
  app.add_option("-r,--repeat", repeat, "Track each sequence N times and report the median time (results written once)")
      ->check(CLI::Range(1, 1000));
  app.add_option("--json", json_path, "Write the per-sequence figures as JSON to this file");
  app.add_flag("--print-config", print_config, "Print the effective configuration and exit");
  app.add_flag("-q,--quiet", quiet, "No progress bar and no per-sequence lines");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  try {
    const InputFormat format = cort::app::parseInputFormat(format_name);
    std::vector<std::string> notes;
    const auto inputs = cort::app::discoverSequences(input, format, splitList(sequences_arg), embeddings, notes);
    const InputFormat detected = inputs.front().format;

    config::CortConfig loaded = loadConfiguration(config_name, detected, overrides);
    TrackerConfig& base = loaded.tracker;
    if (threads >= 0) base.threads = threads;
    if (!groups.empty()) {
      base.monolithic_groups = false;
      base.groups.clear();
      if (groups == "all") {
        base.monolithic_groups = true;
      } else if (groups != "per-class") {
        base.groups = ClassGroups::parseSpecs(groups);
      }
    }
    // The configuration's `mode` applies unless --mode says otherwise.
    if (app.count("--mode") == 0) modes_arg = toString(loaded.mode);
    std::vector<ModeRun> modes;
    for (const auto& m : splitList(modes_arg)) modes.push_back({parseTrackerMode(m), m});
    if (modes.empty()) throw std::invalid_argument("--mode needs at least one mode");
    for (const auto& m : modes) {
      TrackerConfig c = base;
      applyMode(c, m.mode);
      validate(c);
      if (m.mode == TrackerMode::Monolithic && !groups.empty() && groups != "all") {
        throw std::invalid_argument("--groups conflicts with --mode monolithic (which is one group of every class)");
      }
    }
    if (print_config) {
      std::cout << config::toYaml(loaded);
      return 0;
    }

    const bool mot_output = output_format.empty() ? detected == InputFormat::Mot : output_format == "mot";
    if (!output_format.empty() && output_format != "mot" && output_format != "kitti") {
      throw std::invalid_argument("--output-format must be mot or kitti");
    }
    const bool single_file = inputs.size() == 1 && modes.size() == 1 && !output.empty() &&
                             !fs::is_directory(output) && fs::path(output).has_extension();
    const fs::path out_root = output.empty() ? fs::path("out/cort-track") : fs::path(output);

    const ClassNames classes(base.classes);
    for (const auto& n : notes) std::cerr << "cort-track: " << n << "\n";
    if (!quiet) {
      std::cerr << "cort-track: " << inputs.size() << " sequence(s), " << cort::app::toString(detected) << " input, modes "
                << modes_arg << ", groups " << makeClassGroups(base, classes).describe() << ", threads "
                << resolveThreadCount(base.threads) << "\n";
    }

    std::vector<SequenceStats> all;
    ProgressBar bar(inputs.size() * modes.size() * 1000, !quiet);
    std::size_t step_index = 0;
    if (!quiet) {
      std::printf("%-16s %-11s %7s %8s %7s %10s %10s %10s\n", "sequence", "mode", "frames", "dets", "tracks",
                  "us/frame", "match us", "frames/s");
    }
    for (const auto& in : inputs) {
      bar.update(step_index * modes.size() * 1000, in.name + " (reading)");
      const io::DetectionSequence seq = cort::app::loadSequence(in, classes);
      std::size_t dets = 0;
      for (const auto& f : seq.frames) dets += f.detections.size();

      std::vector<std::vector<double>> us(modes.size()), match(modes.size());
      std::vector<SequenceStats> stats(modes.size());
      // Repeats alternate between modes so that both see the same machine noise.
      for (int r = 0; r < repeat; ++r) {
        for (std::size_t m = 0; m < modes.size(); ++m) {
          TrackerConfig c = base;
          applyMode(c, modes[m].mode);
          SequenceStats& s = stats[m];
          std::ofstream file;
          if (r == 0) {
            s.sequence = in.name;
            s.mode = modes[m].label;
            s.frames = seq.frames.size();
            s.detections = dets;
            fs::path target = single_file ? out_root
                                          : (modes.size() > 1 ? out_root / modes[m].label : out_root) / (in.name + ".txt");
            if (target.has_parent_path()) fs::create_directories(target.parent_path());
            file.open(target, std::ios::binary);
            if (!file) throw std::runtime_error(target.string() + ": cannot write result file");
            s.output = target.string();
          }
          double total = 0.0, matched = 0.0;
          ProgressBar& b = bar;
          trackSequence(c, seq, mot_output, r == 0 ? &file : nullptr, s, total, matched, b,
                        (step_index * modes.size() + m) * 1000);
          if (r == 0) {
            file.close();
            if (!file) throw std::runtime_error(s.output + ": write failed");
          }
          const double n = std::max<double>(1.0, static_cast<double>(seq.frames.size()));
          us[m].push_back(total / n);
          match[m].push_back(matched / n);
        }
      }
      for (std::size_t m = 0; m < modes.size(); ++m) {
        stats[m].us_per_frame = median(us[m]);
        stats[m].match_us_per_frame = median(match[m]);
        if (!quiet) {
          bar.clear();
          std::printf("%-16s %-11s %7zu %8zu %7zu %10.2f %10.2f %10.0f\n", stats[m].sequence.c_str(),
                      stats[m].mode.c_str(), stats[m].frames, stats[m].detections, stats[m].tracks,
                      stats[m].us_per_frame, stats[m].match_us_per_frame,
                      stats[m].us_per_frame > 0 ? 1e6 / stats[m].us_per_frame : 0.0);
          std::fflush(stdout);
        }
        all.push_back(stats[m]);
      }
      ++step_index;
    }
    bar.clear();

    // Totals per mode: frame-weighted time, so long sequences count for what they are.
    nlohmann::json json;
    json["input"] = input;
    json["threads"] = resolveThreadCount(base.threads);
    json["repeat"] = repeat;
    double first_us = 0.0;
    for (std::size_t m = 0; m < modes.size(); ++m) {
      std::size_t frames = 0, dets = 0, tracks = 0;
      double weighted = 0.0, weighted_match = 0.0;
      for (const auto& s : all) {
        if (s.mode != modes[m].label) continue;
        frames += s.frames;
        dets += s.detections;
        tracks += s.tracks;
        weighted += s.us_per_frame * static_cast<double>(s.frames);
        weighted_match += s.match_us_per_frame * static_cast<double>(s.frames);
        json["sequences"].push_back({{"sequence", s.sequence}, {"mode", s.mode}, {"frames", s.frames},
                                     {"detections", s.detections}, {"tracks", s.tracks},
                                     {"us_per_frame", s.us_per_frame}, {"match_us_per_frame", s.match_us_per_frame},
                                     {"max_us", s.max_us}, {"output", s.output}});
      }
      const double mean_us = frames ? weighted / static_cast<double>(frames) : 0.0;
      if (m == 0) first_us = mean_us;
      json["modes"].push_back({{"mode", modes[m].label}, {"frames", frames}, {"detections", dets},
                               {"tracks", tracks}, {"us_per_frame", mean_us},
                               {"match_us_per_frame", frames ? weighted_match / static_cast<double>(frames) : 0.0},
                               {"frames_per_second", mean_us > 0 ? 1e6 / mean_us : 0.0},
                               {"time_ratio_to_first_mode", first_us > 0 ? mean_us / first_us : 0.0}});
      if (!quiet) {
        std::printf("%-16s %-11s %7zu %8zu %7zu %10.2f %10.2f %10.0f", "TOTAL", modes[m].label.c_str(), frames, dets,
                    tracks, mean_us, frames ? weighted_match / static_cast<double>(frames) : 0.0,
                    mean_us > 0 ? 1e6 / mean_us : 0.0);
        if (m > 0 && first_us > 0) std::printf("   (%.2fx the time of %s)", mean_us / first_us, modes[0].label.c_str());
        std::printf("\n");
      }
    }
    if (!json_path.empty()) {
      std::ofstream j(json_path);
      j << json.dump(2) << "\n";
      if (!j) throw std::runtime_error(json_path + ": cannot write JSON");
    }
    if (!quiet) {
      std::cerr << "cort-track: results in "
                << (single_file ? out_root.string() : out_root.string() + "/") << "\n";
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cort-track: error: " << e.what() << "\n";
    return 1;
  }
}
