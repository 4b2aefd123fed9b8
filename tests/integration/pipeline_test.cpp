// The whole pipeline, as separate processes: cort-replay -> cort-tracker -> cort-record, checked
// against cort-track byte for byte, and the flow control between them (a slow subscriber with
// and without --lossless). The remote-solver variants are in remote_solver_test.cpp. Figures
// are read from each process's --stats JSON.
//
// Start-up order comes from the processes' own waits, never from sleeps: cort-tracker
// --wait-subscribers 1 subscribes to detections only once the recorder (or this test's reader)
// is matched, and cort-replay waits for the tracker's readers.
//
// Each test has its own DDS domain (114, 115, 120, 126, 127, 229; 62 for lazy re-ID).

#include <algorithm>
#include <atomic>
#include <map>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/dds/convert.hpp"
#include "cort/tracker/lazy_reid.hpp"
#include "cort/dds/participant.hpp"
#include "cort/dds/qos.hpp"
#include "cort/dds/topic_io.hpp"
#include "cortPubSubTypes.h"
#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

using Child = cort::testing::ChildProcess;

// cort-replay -> cort-tracker -> cort-record gives cort-track's file byte for byte, with the
// groups solved on one thread or on two.
TEST(Pipeline, ReplayTrackerRecordEqualsCortTrack) {
  const fs::path dir = scratchDir("pipeline");
  const auto seq = makeScene(dir / "scene", 150, 17);
  const std::string scene = sceneArgs(dir / "scene");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + scene + " -q -o " + (dir / "track.txt").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    const int domain = 113 + threads;  // 114, 115
    const std::string n = std::to_string(threads);
    const fs::path out = dir / ("out" + n);
    Child record(std::string(CORT_RECORD_BIN) + " -q -o " + out.string() + " --expect-frames " + frames +
                     domainArg(domain) + statsArg(dir / ("record" + n + ".json")),
                 dir / ("record" + n + ".log"));
    Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000 --threads " + n +
                      " --set parallel_min_pairs=0 --wait-subscribers 1 --wait-timeout 30 --frames " + frames +
                      domainArg(domain) + statsArg(dir / ("tracker" + n + ".json")),
                  dir / ("tracker" + n + ".log"));
    const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + scene + " -q --max-speed --wait-timeout 30" +
                                   domainArg(domain));
    ASSERT_EQ(replay.exit_code, 0) << replay.output;
    EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
    EXPECT_EQ(record.wait(60s), 0) << record.log();
    EXPECT_EQ(readFile(out / "scene.txt"), readFile(dir / "track.txt")) << record.log() << tracker.log();
    const auto tracked = readStats(dir / ("tracker" + n + ".json"));
    EXPECT_EQ(count(tracked, "frames"), seq.frames.size());
    EXPECT_EQ(count(tracked, "iou_only_late"), 0u);
    EXPECT_EQ(count(readStats(dir / ("record" + n + ".json")), "frames"), seq.frames.size());
  }
}

// A stop (--frames here; a signal or the idle timeout alike) ends no run, but the frames the
// fixed-lag refiner still holds go out on cort/tracks/refined: its recorder gets every tracked
// frame, as cort-track --fixed-lag writes them for the input up to the stop, byte for byte.
TEST(Pipeline, AStopPublishesTheRefinedFramesStillHeld) {
  constexpr int kDomain = 229;
  constexpr int kTracked = 120;
  const fs::path dir = scratchDir("pipeline-refined-stop");
  makeScene(dir / "scene", 200, 23);
  // The input up to the stop: the scene's first kTracked frames (both files lead with the frame).
  fs::create_directories(dir / "first");
  for (const char* name : {"detections.txt", "embeddings.csv"}) {
    std::ifstream in(dir / "scene" / name);
    std::ofstream out(dir / "first" / name);
    for (std::string line; std::getline(in, line);)
      if (std::stoi(line) < kTracked) out << line << '\n';
  }
  // Backfill and interpolation on, so that the held frames differ from the online ones.
  const std::string refine =
      " --fixed-lag 8 --set offline.backfill_tentative=true --set offline.max_interpolation_gap=5";
  const auto lagged = runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "first") + " -q" + refine +
                                 " -o " + (dir / "lagged.txt").string());
  ASSERT_EQ(lagged.exit_code, 0) << lagged.output;
  const auto online = runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "first") + " -q -o " +
                                 (dir / "online.txt").string());
  ASSERT_EQ(online.exit_code, 0) << online.output;
  ASSERT_NE(readFile(dir / "lagged.txt"), readFile(dir / "online.txt")) << "the refinement changes nothing here";

  Child refined(std::string(CORT_RECORD_BIN) + " -q --topic cort/tracks/refined -o " + (dir / "refined").string() +
                    " --expect-frames " + std::to_string(kTracked) + " --idle-timeout 10" + domainArg(kDomain) +
                    statsArg(dir / "record.json"),
                dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings --join-wait-ms 2000 --lossless" + refine +
                    " --wait-subscribers 1 --wait-timeout 30 --frames " + std::to_string(kTracked) +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + sceneArgs(dir / "scene") +
                                 " -q --max-speed --wait-timeout 30" + domainArg(kDomain));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(refined.wait(60s), 0) << refined.log();
  EXPECT_EQ(count(readStats(dir / "tracker.json"), "frames"), static_cast<std::uint64_t>(kTracked)) << tracker.log();
  EXPECT_EQ(count(readStats(dir / "record.json"), "frames"), static_cast<std::uint64_t>(kTracked)) << refined.log();
  EXPECT_EQ(readFile(dir / "refined" / "scene.txt"), readFile(dir / "lagged.txt")) << tracker.log();
}

// Lazy re-ID over DDS gives cort-track's lazy file byte for byte: cort-replay publishes the
// detections only, cort-tracker (reid.mode lazy) asks for embeddings on cort/embedding_requests,
// and this test answers as cort-reid --mode lazy would, from the scene's embeddings file, with
// exactly the rows asked for. The same rows reach the same Tracker::prepare + step offline.
TEST(Pipeline, LazyReidOverDdsEqualsCortTrackLazy) {
  constexpr int kDomain = 62;
  const fs::path dir = scratchDir("pipeline-lazy");
  const auto seq = makeScene(dir / "scene", 150, 23);
  const std::string lazy = " --set reid.mode=lazy --set reid.refresh_period=10";
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + sceneArgs(dir / "scene") + lazy + " -q -o " +
                                (dir / "track.txt").string() + " --stats " + (dir / "track.json").string());
  ASSERT_EQ(track.exit_code, 0) << track.output;
  const std::string frames = std::to_string(seq.frames.size());

  // The stand-in for cort-reid --mode lazy.
  cort::dds::Participant participant("lazy-reid-stand-in", kDomain);
  cort::dds::Reader<cort::msg::EmbeddingRequest, cort::msg::EmbeddingRequestPubSubType> requests(
      participant, cort::dds::topic::kEmbeddingRequests, cort::dds::embeddingRequestsQos());
  cort::dds::Writer<cort::msg::EmbeddingFrame, cort::msg::EmbeddingFramePubSubType> answers(
      participant, cort::dds::topic::kEmbeddings, cort::dds::embeddingsQos());
  std::atomic<bool> done{false};
  std::uint64_t asked = 0, requests_seen = 0;
  std::map<std::int64_t, std::vector<int>> asked_rows;  // frame -> rows, as requested over DDS
  std::thread reid([&] {
    while (!done) {
      auto r = requests.take(20ms);
      if (!r) continue;
      ++requests_seen;
      // The tracker's embeddings reader exists before its first request; make sure it is matched
      // (a VOLATILE sample written before the match would never reach it).
      EXPECT_TRUE(answers.waitForReaders(1, 10s));
      const std::vector<int> rows(r->detection_index().begin(), r->detection_index().end());
      asked += rows.size();
      asked_rows[r->frame()] = rows;
      const auto& frame = seq.frames.at(static_cast<std::size_t>(r->frame()));
      EXPECT_EQ(frame.number, r->frame());
      EXPECT_TRUE(answers.write(cort::dds::toEmbeddingsMessage(frame, r->stream().to_string(), "synthetic", rows)));
    }
  });

  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "out").string() + " --expect-frames " + frames +
                   domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  Child tracker(std::string(CORT_TRACKER_BIN) + " -q -c synthetic --embeddings" + lazy +
                    " --reid-wait-ms 10000 --wait-subscribers 1 --wait-timeout 30 --frames " + frames +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + (dir / "scene" / "detections.txt").string() +
                                 " -c synthetic -q --max-speed --wait-timeout 30" + domainArg(kDomain));
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  done = true;
  reid.join();
  EXPECT_EQ(readFile(dir / "out" / "scene.txt"), readFile(dir / "track.txt")) << tracker.log();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "frames"), seq.frames.size());
  EXPECT_EQ(count(tracked, "reid_timeouts"), 0u) << tracked.dump();
  EXPECT_EQ(count(tracked, "reid_mismatched"), 0u);
  EXPECT_EQ(count(tracked, "reid_requests"), requests_seen);
  // The rows asked for over DDS, frame by frame, are those the core asks for offline.
  auto config = cort::config::parseConfig(*cort::config::presetYaml("synthetic"), "preset synthetic",
                                          {"reid.mode=lazy", "reid.refresh_period=10"});
  cort::applyMode(config.tracker, config.mode);
  cort::Tracker offline_tracker(config.tracker);
  for (cort::Frame f : seq.frames) {
    const std::vector<int> rows = offline_tracker.prepare(f, cort::embeddingNeed(f.number, 10));
    if (!rows.empty() || asked_rows.count(f.number)) {
      EXPECT_EQ(asked_rows[f.number], rows) << "frame " << f.number;
      if (asked_rows[f.number] != rows) break;
    }
    cort::keepOnlyEmbeddings(f, rows);
    offline_tracker.step(f);
  }
  // The rows asked for over DDS are those cort-track used.
  const auto offline = readStats(dir / "track.json");
  EXPECT_EQ(asked, offline["modes"][0]["embeddings"].get<std::uint64_t>());
  std::uint64_t detections = 0;
  for (const auto& f : seq.frames) detections += f.detections.size();
  EXPECT_LT(2 * asked, detections);
}

// A 3000-frame scene replayed at full speed into cort-tracker (plus `tracker_args`), whose tracks
// a slow subscriber in this process reads through a 16-sample queue, 0.5 ms per frame (about
// 2000 frames/s at best, a fifth of the tracker's pace). Back-pressure, if any, reaches the
// tracker after 16 + 1024 (reader history) frames.
struct SlowSubscriberRun {
  std::size_t published = 0;
  std::vector<std::int64_t> received;  // frame numbers, in arrival order
  std::uint64_t lost = 0, dropped = 0;
  int replay_exit = -1, tracker_exit = -1;
  std::string tracker_log;
  nlohmann::json tracker_stats;
};

SlowSubscriberRun runSlowSubscriber(int domain, const std::string& name, const std::string& tracker_args) {
  const fs::path dir = scratchDir(name);
  const auto seq = makeScene(dir / "scene", 3000, 31);
  SlowSubscriberRun run;
  run.published = seq.frames.size();
  cort::dds::Participant participant(name, domain);
  cort::dds::Reader<cort::msg::TrackFrame, cort::msg::TrackFramePubSubType> reader(participant, cort::dds::topic::kTracks,
                                                                          cort::dds::tracksQos(), 16);
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c synthetic --wait-subscribers 1 --frames " +
                    std::to_string(seq.frames.size()) + " " + tracker_args + domainArg(domain) +
                    statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  Child replay(std::string(CORT_REPLAY_BIN) + " " + (dir / "scene" / "detections.txt").string() +
                   " -c synthetic -q --max-speed --wait-timeout 30" + domainArg(domain),
               dir / "replay.log");
  const auto deadline = std::chrono::steady_clock::now() + 120s;
  auto last_arrival = std::chrono::steady_clock::now();
  while (run.received.size() + reader.lost() < seq.frames.size() && std::chrono::steady_clock::now() < deadline) {
    auto m = reader.take(100ms);
    if (!m) {
      if (!run.received.empty() && std::chrono::steady_clock::now() - last_arrival > 5s) break;  // nothing more comes
      continue;
    }
    last_arrival = std::chrono::steady_clock::now();
    run.received.push_back(m->frame());
    std::this_thread::sleep_for(500us);  // the slow subscriber
  }
  run.replay_exit = replay.wait(60s);
  run.tracker_exit = tracker.wait(60s);
  run.tracker_log = tracker.log();
  run.tracker_stats = readStats(dir / "tracker.json");
  run.lost = reader.lost();
  run.dropped = reader.dropped();
  return run;
}

// cort-tracker --lossless with a subscriber slower than the tracker: cort/tracks waits for it,
// the tracker waits, cort-replay --max-speed waits, and every frame arrives, in order.
TEST(Pipeline, LosslessTracksWaitForASlowSubscriber) {
  const SlowSubscriberRun run = runSlowSubscriber(120, "pipeline-lossless", "--lossless");
  EXPECT_EQ(run.replay_exit, 0);
  EXPECT_EQ(run.tracker_exit, 0) << run.tracker_log;
  ASSERT_EQ(run.received.size(), run.published) << run.tracker_log;
  for (std::size_t i = 0; i < run.received.size(); ++i) ASSERT_EQ(run.received[i], static_cast<std::int64_t>(i));
  EXPECT_EQ(run.dropped, 0u);
  EXPECT_EQ(run.lost, 0u);
  EXPECT_EQ(count(run.tracker_stats, "frames"), run.published) << run.tracker_log;
  EXPECT_EQ(count(run.tracker_stats, "dropped"), 0u) << run.tracker_log;
  EXPECT_EQ(count(run.tracker_stats, "publish_failures"), 0u) << run.tracker_log;
  EXPECT_EQ(count(run.tracker_stats, "lost"), 0u) << run.tracker_log;
}

// The real-time default: the tracker never waits for a subscriber, so a slow one may lose frames,
// but never silently: every frame is either received or counted lost, and what arrives is in order.
TEST(Pipeline, ASlowSubscriberWithoutLosslessCountsWhatItLoses) {
  const SlowSubscriberRun run = runSlowSubscriber(126, "pipeline-lossy", "");
  EXPECT_EQ(run.replay_exit, 0);
  EXPECT_EQ(run.tracker_exit, 0) << run.tracker_log;
  EXPECT_TRUE(std::is_sorted(run.received.begin(), run.received.end()));
  EXPECT_EQ(std::adjacent_find(run.received.begin(), run.received.end()), run.received.end());  // no repeats
  EXPECT_EQ(run.received.size() + run.lost, run.published) << "received " << run.received.size() << ", lost " << run.lost;
  EXPECT_EQ(count(run.tracker_stats, "frames"), run.published) << "the tracker itself tracked every frame";
  std::cout << "slow subscriber: received " << run.received.size() << ", counted lost " << run.lost << "\n";
}

// Real data, many streams: the ten KITTI dev sequences (PointRCNN detections) replayed at full
// speed, one DDS stream each, tracked by cort-tracker (--lossless) and recorded, give cort-track's
// files byte for byte. cort-track runs online only here: the offline refinement of the kitti
// preset needs whole sequences and does not apply to cort/tracks. With --fixed-lag 10 the
// service also publishes cort/tracks/refined, the refinement within 10 frames, recorded as
// cort-track --fixed-lag 10 writes it, byte for byte. Skips without the data.
TEST(Pipeline, KittiDevSplitOverDdsEqualsCortTrack) {
  constexpr int kDomain = 127;
  const char* data = std::getenv("CORT_SHARED_DATA");
  const fs::path detections = fs::path(data ? data : "") / "kitti" / "detections" / "pointrcnn";
  if (data == nullptr || !fs::is_directory(detections / "Car"))
    GTEST_SKIP() << "KITTI PointRCNN detections not found (CORT_SHARED_DATA=" << (data ? data : "unset")
                 << "); this test needs ../shared/data";
  const fs::path dir = scratchDir("pipeline-kitti");
  const auto track = runCommand(std::string(CORT_TRACK_BIN) + " " + detections.string() + " -c kitti -q -o " +
                                (dir / "track").string() +
                                " --set offline.backfill_tentative=false --set offline.max_interpolation_gap=0"
                                " --set offline.min_track_hits=0");
  ASSERT_EQ(track.exit_code, 0) << track.output;
  // The fixed-lag refined output (cort/tracks/refined) is cort-track --fixed-lag's, with the
  // preset's offline.* refinement.
  const auto lagged = runCommand(std::string(CORT_TRACK_BIN) + " " + detections.string() + " -c kitti -q -o " +
                                 (dir / "lagged").string() + " --fixed-lag 10");
  ASSERT_EQ(lagged.exit_code, 0) << lagged.output;
  Child record(std::string(CORT_RECORD_BIN) + " -q -o " + (dir / "live").string() + " --expect-frames 4100" +
                   domainArg(kDomain) + statsArg(dir / "record.json"),
               dir / "record.log");
  Child refined(std::string(CORT_RECORD_BIN) + " -q --topic cort/tracks/refined -o " + (dir / "refined").string() +
                    " --expect-frames 4100" + domainArg(kDomain),
                dir / "refined.log");
  // The last run's refined frames come out when its end_of_stream arrives (a stop would publish
  // them too: AStopPublishesTheRefinedFramesStillHeld).
  Child tracker(std::string(CORT_TRACKER_BIN) + " -c kitti --lossless --fixed-lag 10 --wait-subscribers 2 --idle-timeout 3" +
                    domainArg(kDomain) + statsArg(dir / "tracker.json"),
                dir / "tracker.log");
  const auto replay = runCommand(std::string(CORT_REPLAY_BIN) + " " + detections.string() +
                                 " -c kitti -q --max-speed --wait-timeout 30" + domainArg(kDomain) +
                                 statsArg(dir / "replay.json"));
  ASSERT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_EQ(count(readStats(dir / "replay.json"), "frames"), 4100u);
  EXPECT_EQ(tracker.wait(60s), 0) << tracker.log();
  EXPECT_EQ(record.wait(60s), 0) << record.log();
  EXPECT_EQ(refined.wait(60s), 0) << refined.log();
  const auto tracked = readStats(dir / "tracker.json");
  EXPECT_EQ(count(tracked, "streams"), 10u) << tracker.log();
  EXPECT_EQ(count(tracked, "frames"), 4100u) << tracker.log();
  const auto recorded = readStats(dir / "record.json");
  EXPECT_EQ(count(recorded, "stream_count"), 10u);
  int files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "track")) {
    const fs::path live = dir / "live" / entry.path().filename();
    ASSERT_TRUE(fs::exists(live)) << live << "\n" << record.log();
    EXPECT_EQ(readFile(live), readFile(entry.path())) << entry.path().filename();
    ++files;
  }
  EXPECT_EQ(files, 10);
  files = 0;
  for (const auto& entry : fs::directory_iterator(dir / "lagged")) {
    const fs::path live = dir / "refined" / entry.path().filename();
    ASSERT_TRUE(fs::exists(live)) << live << "\n" << refined.log();
    EXPECT_EQ(readFile(live), readFile(entry.path())) << "refined " << entry.path().filename();
    ++files;
  }
  EXPECT_EQ(files, 10);
}

}  // namespace
