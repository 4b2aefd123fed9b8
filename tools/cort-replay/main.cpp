// cort-replay: publishes recorded detections (and embeddings) on DDS, frame by frame, at the
// recorded rate or faster, so the tracker service can be run on datasets as if from a camera.

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/shutdown_signal.hpp"
#include "cort/dds/topic_io.hpp"
#include "cort/io/formats.hpp"
#include "cortPubSubTypes.h"
#include "cort/app/progress_bar.hpp"
#include "cort/app/sequence_source.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using cort::app::InputFormat;
using Clock = std::chrono::steady_clock;
using DetectionsWriter = cort::dds::Writer<cort::msg::DetectionFrame, cort::msg::DetectionFramePubSubType>;
using EmbeddingsWriter = cort::dds::Writer<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType>;

namespace {

constexpr const char* kDescription = R"(cort-replay: publish recorded detections on DDS.

Reads the detection sequences of INPUT (the layouts cort-track accepts) and publishes every frame
as a cort::msg::DetectionFrame on cort/detections, and, with --embeddings, a cort::msg::EmbeddingFrame on
cort/embeddings (every frame; dimension 0 when a frame has none). One DDS stream (the `stream`
key) per sequence, named after the sequence (--stream renames a single one). Sequences are
published one after another. DetectionFrame.stamp_ns is the steady clock at publication, so a
subscriber on the same host can measure latency.

INPUT layouts (--format auto tells them apart):
  kitti      a KITTI tracking label_02-layout file (18th column = score) or a folder of them
  mot        a MOTChallenge det.txt, a sequence folder with det/det.txt (and seqinfo.ini), or a
             folder of sequence folders
  pointrcnn  a root holding Pedestrian/ Car/ Cyclist/ with <sequence>.txt in each

Class names come from --config (a YAML file or preset: default, kitti, mot, synthetic); without
it the preset matching the input format (mot or kitti).

Rate: --rate HZ, default the recorded rate (MOT seqinfo.ini frameRate, else 10 Hz as KITTI),
times --speed. --max-speed publishes as fast as RELIABLE flow control allows, without loss.
Image size in the messages: seqinfo.ini imWidth x imHeight, else 1242x375, or --image-size.

Before publishing, waits up to --wait-timeout seconds for --wait-subscribers matched readers of
cort/detections (and of cort/embeddings when used); without them it warns and publishes anyway.
At the end it waits for every RELIABLE sample to be acknowledged and prints
"published N frames (M detections) in T s".

Domain: --domain, else the CORT_DOMAIN_ID environment variable, else 0.
Exit status: 0 on success, 1 on bad input or configuration or a DDS failure, 2 on bad
command-line options, 130 when interrupted (SIGINT/SIGTERM; exits cleanly).)";

struct OptionError : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

cort::config::CortConfig loadConfiguration(const std::string& name_or_path, InputFormat format) {
  std::string chosen = name_or_path;
  if (chosen.empty()) chosen = format == InputFormat::Mot ? "mot" : "kitti";
  return cort::config::loadConfigOrPreset(chosen);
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

std::pair<std::uint32_t, std::uint32_t> parseImageSize(const std::string& s) {
  unsigned w = 0, h = 0;
  char x = 0, extra = 0;
  if (std::sscanf(s.c_str(), "%u%c%u%c", &w, &x, &h, &extra) != 3 || (x != 'x' && x != 'X') || w == 0 || h == 0)
    throw OptionError("--image-size must be WxH, e.g. 1242x375 (got '" + s + "')");
  return {w, h};
}

// Waits for `count` readers in short slices so that Ctrl-C stays responsive.
template <class W>
bool waitForReaders(W& writer, int count, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!cort::dds::shutdownRequested()) {
    if (writer.waitForReaders(count, 50ms)) return true;
    if (Clock::now() >= deadline) return false;
  }
  return false;
}

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{kDescription, "cort-replay"};
  app.get_formatter()->column_width(34);
  std::string input, format_name = "auto", config_name, embeddings, sequences_arg, stream_name, reliability = "reliable",
                     image_size;
  double rate = 0.0, speed = 1.0, wait_timeout = 10.0;
  int domain = -1, wait_subscribers = 1;
  bool max_speed = false, quiet = false;

  app.add_option("input", input, "Detections: a file, a sequence folder or a folder of sequences")->required();
  app.add_option("--format", format_name, "Input layout: auto, kitti, mot, pointrcnn")->capture_default_str();
  app.add_option("-c,--config", config_name, "YAML file or preset name for the class names (default: kitti, or mot for MOT input)");
  app.add_option("-e,--embeddings", embeddings, "Embeddings CSV, or a folder of <sequence>.csv; also publishes cort/embeddings");
  app.add_option("-s,--sequences", sequences_arg, "Only these sequences (comma list)");
  app.add_option("--stream", stream_name, "Stream name for a single sequence (default: the sequence name)");
  app.add_option("--rate", rate, "Frames per second (default: the recorded rate: seqinfo frameRate, else 10)");
  app.add_option("--speed", speed, "Multiple of the rate, e.g. 2 = twice as fast")->capture_default_str();
  app.add_flag("--max-speed", max_speed, "As fast as RELIABLE flow control allows (no pacing, no loss)");
  app.add_option("--reliability", reliability, "reliable or best-effort (detections and embeddings)")->capture_default_str();
  app.add_option("--domain", domain, "DDS domain id 0..232 (default: $CORT_DOMAIN_ID, else 0)");
  app.add_option("--wait-subscribers", wait_subscribers, "Matched readers to wait for before publishing (0 = none)")
      ->capture_default_str();
  app.add_option("--wait-timeout", wait_timeout, "Seconds to wait for them")->capture_default_str();
  app.add_option("--image-size", image_size, "WxH written in the messages (default: seqinfo, else 1242x375)");
  app.add_flag("-q,--quiet", quiet, "No progress and no per-sequence lines (the summary still prints)");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }

  std::optional<std::pair<std::uint32_t, std::uint32_t>> forced_size;
  cort::dds::Reliability rel = cort::dds::Reliability::Reliable;
  InputFormat format = InputFormat::Auto;
  try {
    if (!(speed > 0.0)) throw OptionError("--speed must be positive");
    if (app.count("--rate") && !(rate > 0.0)) throw OptionError("--rate must be positive");
    if (wait_subscribers < 0) throw OptionError("--wait-subscribers must be >= 0");
    if (!(wait_timeout >= 0.0)) throw OptionError("--wait-timeout must be >= 0");
    if (reliability == "best-effort") {
      rel = cort::dds::Reliability::BestEffort;
      if (max_speed) std::cerr << "cort-replay: warning: --max-speed with best-effort may lose frames\n";
    } else if (reliability != "reliable") {
      throw OptionError("--reliability must be reliable or best-effort");
    }
    if (!image_size.empty()) forced_size = parseImageSize(image_size);
    domain = cort::dds::resolveDomainId(domain);
    format = cort::app::parseInputFormat(format_name);
  } catch (const std::exception& e) {
    std::cerr << "cort-replay: error: " << e.what() << "\n";
    return 2;
  }

  cort::dds::installShutdownHandlers();
  try {
    std::vector<std::string> notes;
    const auto inputs = cort::app::discoverSequences(input, format, splitList(sequences_arg), embeddings, notes);
    if (!stream_name.empty() && inputs.size() != 1) {
      std::cerr << "cort-replay: error: --stream needs a single sequence (input has " << inputs.size() << ")\n";
      return 2;
    }
    const cort::config::CortConfig config = loadConfiguration(config_name, inputs.front().format);
    const cort::ClassNames classes(config.tracker.classes);
    for (const auto& n : notes) std::cerr << "cort-replay: " << n << "\n";

    cort::dds::Participant participant("cort-replay", domain);
    DetectionsWriter detections(participant, cort::dds::topic::kDetections, cort::dds::detectionsQos(rel));
    std::unique_ptr<EmbeddingsWriter> embeddings_writer;
    if (!embeddings.empty())
      embeddings_writer = std::make_unique<EmbeddingsWriter>(participant, cort::dds::topic::kEmbeddings,
                                                             cort::dds::embeddingsQos(rel));
    if (wait_subscribers > 0) {
      if (!quiet)
        std::cerr << "cort-replay: domain " << domain << ", waiting for " << wait_subscribers << " subscriber(s)\n";
      bool ok = waitForReaders(detections, wait_subscribers, wait_timeout);
      if (ok && embeddings_writer) ok = waitForReaders(*embeddings_writer, wait_subscribers, wait_timeout);
      if (!cort::dds::shutdownRequested() && !ok)
        std::cerr << "cort-replay: warning: fewer than " << wait_subscribers << " subscriber(s) after " << wait_timeout
                  << " s; publishing anyway\n";
    }

    // RELIABLE KEEP_LAST replaces unacknowledged samples once the history (kDetectionsDepth per
    // stream) is full, so at full speed wait for acknowledgments every half history.
    const bool reliable = rel == cort::dds::Reliability::Reliable;
    constexpr std::size_t kAckEvery = cort::dds::kDetectionsDepth / 2;
    const auto ack = [&] {
      while (!cort::dds::shutdownRequested()) {
        const bool done = detections.waitForAcknowledgments(100ms) &&
                          (!embeddings_writer || embeddings_writer->waitForAcknowledgments(100ms));
        if (done) return true;
      }
      return false;
    };

    std::size_t total_frames = 0, total_dets = 0;
    const auto start = Clock::now();
    cort::app::ProgressBar bar(inputs.size() * 1000, !quiet);
    for (std::size_t s = 0; s < inputs.size() && !cort::dds::shutdownRequested(); ++s) {
      const auto& in = inputs[s];
      const cort::io::DetectionSequence seq = cort::app::loadSequence(in, classes);
      const std::string stream = stream_name.empty() ? in.name : stream_name;
      double recorded_rate = 10.0;
      cort::dds::StreamInfo info{stream, 0, 1242, 375};
      if (!in.seqinfo.empty()) {
        const cort::io::SeqInfo si = cort::io::readSeqInfo(in.seqinfo);
        if (si.frame_rate > 0) recorded_rate = si.frame_rate;
        if (si.width > 0 && si.height > 0) {
          info.width = static_cast<std::uint32_t>(si.width);
          info.height = static_cast<std::uint32_t>(si.height);
        }
      }
      if (forced_size) std::tie(info.width, info.height) = *forced_size;
      const double hz = (rate > 0 ? rate : recorded_rate) * speed;
      const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(1.0 / hz));

      std::size_t dets = 0, frames = 0;
      const auto seq_start = Clock::now();
      auto next = seq_start;
      for (const cort::Frame& frame : seq.frames) {
        if (cort::dds::shutdownRequested()) break;
        if (!max_speed) {
          while (Clock::now() < next && !cort::dds::shutdownRequested())
            std::this_thread::sleep_for(std::min<Clock::duration>(next - Clock::now(), 100ms));
          next += period;
        } else if (reliable && frames > 0 && frames % kAckEvery == 0) {
          if (!ack()) break;
        }
        info.stamp_ns = nowNs();
        // Embeddings first: the tracker joins them to the detections of the same frame.
        if (embeddings_writer && !embeddings_writer->write(cort::dds::toEmbeddingsMessage(frame, stream, "recorded")))
          throw std::runtime_error("cort/embeddings: write failed at " + stream + " frame " + std::to_string(frame.number));
        if (!detections.write(cort::dds::toDetectionsMessage(frame, info)))
          throw std::runtime_error("cort/detections: write failed at " + stream + " frame " + std::to_string(frame.number));
        ++frames;
        dets += frame.detections.size();
        if ((frames & 63) == 0) bar.update(s * 1000 + frames * 1000 / seq.frames.size(), stream);
      }
      total_frames += frames;
      total_dets += dets;
      if (!quiet) {
        bar.clear();
        const double secs = std::chrono::duration<double>(Clock::now() - seq_start).count();
        std::cerr << "cort-replay: " << stream << ": " << frames << " frames, " << dets << " detections in " << secs
                  << " s (" << (max_speed ? std::string("max speed") : std::to_string(static_cast<int>(hz + 0.5)) + " Hz") << ")\n";
      }
    }
    bar.clear();
    if (reliable) ack();
    const double secs = std::chrono::duration<double>(Clock::now() - start).count();
    std::printf("published %zu frames (%zu detections) in %.3f s (%.0f frames/s)\n", total_frames, total_dets, secs,
                secs > 0 ? static_cast<double>(total_frames) / secs : 0.0);
    if (cort::dds::shutdownRequested()) {
      std::cerr << "cort-replay: interrupted\n";
      return 130;
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "cort-replay: error: " << e.what() << "\n";
    return 1;
  }
}
