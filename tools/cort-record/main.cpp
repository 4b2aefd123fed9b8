// cort-record: subscribes to cort/tracks and writes one MOTChallenge or KITTI result file per
// stream, optionally measuring the end-to-end latency from the detections' stamp.

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/io/formats.hpp"
#include "cort/app/latency_histogram.hpp"
#include "cort/app/reported_track_count.hpp"
#include "cort/tracker/tracker.hpp"
#include "cortPubSubTypes.h"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using TracksReader = cort::dds::Reader<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType>;

namespace {

constexpr const char* kDescription = R"(cort-record: write the tracks published on DDS to result files.

Subscribes to cort/tracks (cort::msg::TrackFrame, RELIABLE) and writes OUT/<stream>.txt per stream
('/' and other unsafe characters in stream names become '_'), in KITTI tracking (default) or
MOTChallenge results format. The rows are the tracks cort-track would write: chosen with the
configuration's `output` section (default: effective and matched tracks only).

Frames are written in frame order per stream: a frame arriving ahead of a missing one is held
until the gap fills (or at exit); a repeated frame is ignored with a warning.

Class names (KITTI needs them) and the output section come from --config: a YAML file or a
preset (default, kitti, mot, synthetic); default preset kitti.

Stops on SIGINT/SIGTERM (exit 0, files flushed), after --count messages, once --expect-frames
frames were received, or after --idle-timeout seconds without messages (once one arrived).
--latency measures now - stamp_ns (the steady clock, as cort-replay stamps; same host only) per
message and prints p50/p99/max in microseconds at exit (and writes them to --stats FILE as JSON).

Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0.
Exit status: 0 on success, 1 on bad configuration, unwritable output or a DDS failure, 2 on bad
command-line options.)";

cort::config::CortConfig loadConfiguration(const std::string& name_or_path) {
  const std::string chosen = name_or_path.empty() ? "kitti" : name_or_path;
  return cort::config::loadConfigOrPreset(chosen);
}

std::string safeFileName(const std::string& stream) {
  std::string out = stream;
  for (char& c : out) {
    const bool ok = std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.';
    if (!ok) c = '_';
  }
  if (out.empty() || out == "." || out == "..") out = "_" + out;
  return out;
}

// One stream's result file, written in frame order.
struct StreamFile {
  std::string path;
  std::ofstream out;
  bool started = false;
  std::int64_t next = 0;                                       // the frame to write next
  std::map<std::int64_t, std::vector<cort::TrackReport>> held;  // frames that arrived early (all their tracks)
  std::size_t frames = 0, rows = 0;
  cort::app::ReportedTrackCount ids;  // bounded by the live tracks, not by every id ever seen
};

// More frames than this held for one stream: a frame is missing for good, write on.
constexpr std::size_t kMaxHeld = 4096;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-record"};
  app.get_formatter()->column_width(34);
  std::string output, format = "kitti", config_name, stats_path;
  int domain = -1;
  long long count = 0, expect_frames = 0;
  double idle_timeout = 0.0;
  bool echo = false, latency = false, quiet = false, busy_poll = false;

  app.add_option("-o,--output", output, "Output folder (OUT/<stream>.txt)")->required();
  app.add_option("--format", format, "Result format: kitti or mot")->capture_default_str();
  app.add_option("-c,--config", config_name, "YAML file or preset name: class names and `output` (default: kitti)");
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: $CORT_DOMAIN_ID, else 0)");
  app.add_flag("--echo", echo, "Print each Tracks message: stream frame ntracks total_us");
  app.add_option("--count", count, "Exit after N Tracks messages (0 = no limit)");
  app.add_option("--expect-frames", expect_frames, "Exit once N distinct frames (over all streams) arrived (0 = no limit)");
  app.add_option("--idle-timeout", idle_timeout, "Exit after S seconds without messages, once one arrived (0 = never)");
  app.add_flag("--latency", latency, "Measure now - stamp_ns per message; print p50/p99/max (us) at exit");
  app.add_option("--stats", stats_path, "Write the counts and latency figures to this JSON file");
  app.add_flag("--busy-poll", busy_poll, "Poll for tracks instead of sleeping: lower latency, one core kept busy");
  app.add_flag("-q,--quiet", quiet, "Only the summary line");

  try {
    app.parse(argc, argv);
    if (format != "kitti" && format != "mot") throw CLI::ValidationError("--format", "must be kitti or mot");
    if (count < 0 || expect_frames < 0 || idle_timeout < 0)
      throw CLI::ValidationError("--count/--expect-frames/--idle-timeout", "must be >= 0");
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    domain = cort::dds::resolveDomainId(domain);
  } catch (const std::exception& e) {
    std::cerr << "cort-record: error: " << e.what() << "\n";
    return 2;
  }

  cort::dds::installShutdownHandlers();
  try {
    const cort::config::CortConfig config = loadConfiguration(config_name);
    const cort::ClassNames classes(config.tracker.classes);
    const cort::OutputParams& output_params = config.tracker.output;
    const bool mot = format == "mot";
    fs::create_directories(output);

    cort::dds::Participant participant("cort-record", domain);
    // A deep queue: the listener never blocks, and a recorder must not drop what DDS delivered.
    TracksReader reader(participant, cort::dds::topic::kTracks, cort::dds::tracksQos(), 1u << 16);
    if (busy_poll) reader.setWaitMode(cort::dds::WaitMode::Spin);
    if (!quiet) std::cerr << "cort-record: domain " << domain << ", recording cort/tracks to " << output << "/\n";

    std::map<std::string, StreamFile> streams;
    cort::app::LatencyHistogram latencies;  // fixed memory however long the recording runs
    Clock::time_point first_arrival, last_arrival;
    std::size_t messages = 0, distinct = 0, invalid = 0;
    // Frames are written, and their tracks counted, in frame order: a track's Deleted report
    // then always follows its last reported frame, which keeps ReportedTrackCount bounded.
    std::vector<cort::TrackReport> rows;  // reused for every frame
    const auto writeFrame = [&](StreamFile& f, std::int64_t frame, const std::vector<cort::TrackReport>& tracks) {
      f.ids.add(tracks, output_params);
      rows.clear();
      for (const auto& t : tracks)
        if (cort::isReported(t, output_params)) rows.push_back(t);
      if (mot) {
        cort::io::writeMotResults(f.out, frame, rows);
      } else {
        cort::io::writeKittiResults(f.out, frame, rows, classes);
      }
      ++f.frames;
      f.rows += rows.size();
      f.next = frame + 1;
    };
    const auto drain = [&](StreamFile& f, bool all) {
      while (!f.held.empty() && (all || f.held.begin()->first == f.next || f.held.size() > kMaxHeld)) {
        writeFrame(f, f.held.begin()->first, f.held.begin()->second);
        f.held.erase(f.held.begin());
      }
    };

    auto last = Clock::now();
    while (!cort::dds::shutdownRequested()) {
      if ((count > 0 && static_cast<long long>(messages) >= count) ||
          (expect_frames > 0 && static_cast<long long>(distinct) >= expect_frames))
        break;
      auto message = reader.take(100ms);
      const auto now = Clock::now();
      if (!message) {
        if (idle_timeout > 0 && messages > 0 && std::chrono::duration<double>(now - last).count() >= idle_timeout) break;
        continue;
      }
      last = now;
      if (messages++ == 0) first_arrival = now;
      last_arrival = now;
      if (latency) {
        const auto now_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(now.time_since_epoch()).count();
        latencies.add(static_cast<double>(now_ns - message->stamp_ns()) / 1000.0);
      }
      if (echo) {
        std::printf("%s %lld %zu %.1f\n", message->stream().c_str(), static_cast<long long>(message->frame()),
                    message->tracks().size(), static_cast<double>(message->timings().total_us()));
        std::fflush(stdout);
      }
      cort::FrameResult result;
      try {
        result = cort::dds::toFrameResult(*message);
        for (const auto& t : result.tracks)
          if (!mot && (t.class_id < 0 || static_cast<std::size_t>(t.class_id) >= classes.size()))
            throw std::invalid_argument("class id " + std::to_string(t.class_id) + " is not in the configuration");
      } catch (const std::exception& e) {
        ++invalid;
        std::cerr << "cort-record: warning: skipping message (" << message->stream() << "): " << e.what() << "\n";
        continue;
      }
      auto [it, inserted] = streams.try_emplace(message->stream());
      StreamFile& f = it->second;
      if (inserted) {
        f.path = (fs::path(output) / (safeFileName(message->stream()) + ".txt")).string();
        f.out.open(f.path, std::ios::binary);
        if (!f.out) throw std::runtime_error(f.path + ": cannot write result file");
      }
      const std::int64_t frame = message->frame();
      if ((f.started && frame < f.next) || f.held.count(frame)) {
        std::cerr << "cort-record: warning: " << message->stream() << " frame " << frame << " repeated, ignored\n";
        continue;
      }
      ++distinct;
      if (!f.started || frame == f.next) {
        f.started = true;
        writeFrame(f, frame, result.tracks);
      } else {
        f.held.emplace(frame, std::move(result.tracks));
      }
      drain(f, false);
    }

    nlohmann::json stats{{"messages", messages}, {"frames", distinct}, {"invalid", invalid}};
    std::size_t tracks = 0;
    for (auto& [name, f] : streams) {
      drain(f, true);
      f.out.close();
      if (!f.out) throw std::runtime_error(f.path + ": write failed");
      const auto ids = static_cast<std::size_t>(f.ids.count());
      tracks += ids;
      stats["streams"][name] = {{"frames", f.frames}, {"rows", f.rows}, {"tracks", ids}, {"output", f.path}};
      if (!quiet)
        std::printf("%s: %zu frames, %zu rows, %zu tracks -> %s\n", name.c_str(), f.frames, f.rows, ids, f.path.c_str());
    }
    std::printf("recorded %zu messages, %zu streams, %zu tracks%s\n", messages, streams.size(), tracks,
                invalid ? (", " + std::to_string(invalid) + " invalid skipped").c_str() : "");
    // Arrival rate from the first to the last message: the throughput the pipeline sustained.
    const double span_s = std::chrono::duration<double>(last_arrival - first_arrival).count();
    const double arrival_fps = messages > 1 && span_s > 0 ? static_cast<double>(messages - 1) / span_s : 0.0;
    stats["arrival_span_s"] = span_s;
    stats["arrival_fps"] = arrival_fps;
    stats["dropped"] = reader.dropped();
    stats["lost"] = reader.lost();
    if (latency) {
      const double p50 = latencies.percentile(50), p99 = latencies.percentile(99), mx = latencies.max();
      std::printf("latency us: p50 %.1f p99 %.1f max %.1f (%llu messages, %.0f messages/s)\n", p50, p99, mx,
                  static_cast<unsigned long long>(latencies.count()), arrival_fps);
      stats["latency_us"] = {{"p50", p50}, {"p99", p99}, {"max", mx}, {"mean", latencies.mean()}, {"count", latencies.count()}};
    }
    if (reader.dropped() > 0) std::cerr << "cort-record: warning: " << reader.dropped() << " messages dropped\n";
    if (reader.lost() > 0)
      std::cerr << "cort-record: warning: " << reader.lost()
                << " messages lost before they reached the recorder (it fell a whole history behind the tracker;"
                   " run cort-tracker --lossless to make the tracker wait)\n";
    std::fflush(stdout);
    if (!stats_path.empty()) {
      std::ofstream j(stats_path);
      j << stats.dump(2) << "\n";
      if (!j) throw std::runtime_error(stats_path + ": cannot write stats");
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cort-record: error: " << e.what() << "\n";
    return 1;
  }
}
