#pragma once
// What the tests that run CORT's DDS processes (cort-replay, cort-tracker, cort-solver,
// cort-record) share: a synthetic scene written by cort-synth, the command-line pieces, the
// --stats JSON every process writes (tests read figures from it, never from printed text) and the
// shared-memory cleanup after a SIGKILL.

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <thread>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cort/config/presets.hpp"
#include "cort/config/tracker_config_yaml.hpp"
#include "cort/io/formats.hpp"
#include "cort/tracker/class_names.hpp"
#include "integration/child_process.hpp"
#include "integration/run_command.hpp"

namespace cort::testing {

inline const ClassNames& syntheticClasses() {
  static const ClassNames classes({"Car", "Pedestrian", "Cyclist"});
  return classes;
}

// The synthetic preset with its mode applied: what cort-tracker -c synthetic runs.
inline config::CortConfig syntheticTrackerConfig() {
  config::CortConfig c = config::parseConfig(*config::presetYaml("synthetic"), "preset synthetic");
  applyMode(c.tracker, c.mode);
  return c;
}

// deploy/samples/synthetic: the 200-frame demo input with embeddings.
inline std::filesystem::path sample() {
  return std::filesystem::path(CORT_SOURCE_DIR) / "deploy" / "samples" / "synthetic";
}
inline constexpr int kSampleFrames = 200;

// A synthetic KITTI-layout scene with embeddings: dir/detections.txt, dir/embeddings.csv.
inline io::DetectionSequence makeScene(const std::filesystem::path& dir, int frames, int seed) {
  const auto r = runCommand(std::string(CORT_SYNTH_BIN) + " --frames " + std::to_string(frames) + " --seed " +
                            std::to_string(seed) + " --output " + dir.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  auto seq = io::readKittiDetections((dir / "detections.txt").string(), syntheticClasses());
  io::readEmbeddings((dir / "embeddings.csv").string(), seq);
  return seq;
}

inline std::string domainArg(int domain) { return " --domain " + std::to_string(domain); }

// " --stats FILE".
inline std::string statsArg(const std::filesystem::path& file) { return " --stats " + file.string(); }

// The input arguments of cort-replay and cort-track for a makeScene folder: detections,
// embeddings and the synthetic preset.
inline std::string sceneArgs(const std::filesystem::path& scene) {
  return (scene / "detections.txt").string() + " -e " + (scene / "embeddings.csv").string() + " -c synthetic";
}

// A process's --stats JSON; a null value (and a test failure) when it is missing or malformed.
inline nlohmann::json readStats(const std::filesystem::path& file) {
  const std::string text = readFile(file);
  const nlohmann::json j = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  EXPECT_TRUE(j.is_object()) << file << " is not a --stats JSON object: '" << text << "'";
  return j.is_object() ? j : nlohmann::json();
}

// A figure of a --stats JSON (0 when absent; the test then fails on the value).
inline std::uint64_t count(const nlohmann::json& stats, const std::string& key) {
  return stats.is_object() && stats.contains(key) ? stats[key].get<std::uint64_t>() : 0;
}

// A recorded KITTI file has rows right up to the end of the scene (the last frames with
// detections have tracks) and no id twice in a frame. Returns the number of frames with rows.
inline std::size_t checkRows(const std::filesystem::path& recorded, std::int64_t last_frame, const std::string& log) {
  EXPECT_TRUE(std::filesystem::exists(recorded)) << recorded;
  std::int64_t last = -1;
  std::map<std::int64_t, std::set<std::int64_t>> ids;
  for (const auto& row : io::readKittiTracks(recorded.string())) {
    last = std::max<std::int64_t>(last, row.frame);
    EXPECT_TRUE(ids[row.frame].insert(row.id).second) << "id " << row.id << " twice in frame " << row.frame;
  }
  EXPECT_GE(last, last_frame - 5) << log;
  return ids.size();
}

// Waits until `child`'s log contains `text` (a log message, e.g. a start-up line), at most
// `timeout`. False when it did not appear or the process exited first.
inline bool waitForLog(ChildProcess& child, const std::string& text,
                       std::chrono::milliseconds timeout = std::chrono::seconds(30)) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (child.log().find(text) != std::string::npos) return true;
    if (!child.running()) return child.log().find(text) != std::string::npos;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
}

// A SIGKILLed process cannot remove its shared-memory files. `fastdds shm clean` removes the
// data segments no live process uses, but not the port files (fastrtps_port<N> and their
// semaphores). Ports are numbered by domain (7400 + 250 x domain + offsets, RTPS's rule), and a
// test's domain is its own, so once every process of the test has exited (the Child
// destructors run first: this object is declared before them) the domain's port files are
// leftovers, and go.
struct ShmCleanup {
  explicit ShmCleanup(int domain) : domain(domain) {}
  ~ShmCleanup() {
    (void)std::system("fastdds shm clean >/dev/null 2>&1");
    const int first = 7400 + 250 * domain;
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator("/dev/shm", ec)) {
      const std::string name = entry.path().filename().string();
      int port = 0;
      if (std::sscanf(name.c_str(), "fastrtps_port%d", &port) != 1 &&
          std::sscanf(name.c_str(), "sem.fastrtps_port%d", &port) != 1)
        continue;
      if (port >= first && port < first + 250) std::filesystem::remove(entry.path(), ec);
    }
  }
  int domain;
};

}  // namespace cort::testing
