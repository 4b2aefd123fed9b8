// Golden outputs: cort-track's results on the shipped demo sample (whole file) and on the KITTI
// dev split (fingerprints). A change that moves any box or id fails here; when the change is
// intended, regenerate with CORT_UPDATE_GOLDEN=1 and review the diff.

#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "cort/io/formats.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;

namespace cort {
namespace {

const fs::path kSource = CORT_SOURCE_DIR;
const bool kUpdate = std::getenv("CORT_UPDATE_GOLDEN") != nullptr;

std::string track(const std::string& args) {
  const auto r = testing::runCommand(std::string(CORT_TRACK_BIN) + " -q " + args);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return r.output;
}

TEST(Golden, DemoSampleMatchesTheGoldenResultFile) {
  const fs::path sample = kSource / "deploy" / "samples" / "synthetic";
  ASSERT_TRUE(fs::exists(sample / "detections.txt")) << sample;
  const fs::path out = testing::scratchDir("golden-demo");
  track((sample / "detections.txt").string() + " -e " + (sample / "embeddings.csv").string() + " -c synthetic -o " +
        (out / "demo.txt").string());
  const std::string produced = testing::readFile(out / "demo.txt");
  const fs::path golden = kSource / "tests" / "golden" / "synthetic-demo-cort.txt";
  if (kUpdate) testing::writeFile(golden, produced);
  ASSERT_FALSE(produced.empty());
  EXPECT_EQ(produced, testing::readFile(golden)) << "cort-track output differs from " << golden;
}

// KITTI dev split (PointRCNN detections), when ../shared/data is present.
TEST(Golden, KittiDevSplitIsWellFormedAndStable) {
  const char* data = std::getenv("CORT_SHARED_DATA");
  const fs::path root = data ? fs::path(data) / "kitti" / "detections" / "pointrcnn" : fs::path();
  if (!data || !fs::is_directory(root)) {
    GTEST_SKIP() << "KITTI PointRCNN detections not found (CORT_SHARED_DATA=" << (data ? data : "unset")
                 << "); this test needs <data>/kitti/detections/pointrcnn and <data>/kitti/label_02";
  }
  const fs::path labels = fs::path(data) / "kitti" / "label_02";
  const fs::path out = testing::scratchDir("golden-kitti");
  track(root.string() + " -o " + (out / "cort").string());
  track(root.string() + " -t 1 -o " + (out / "one-thread").string());

  std::ostringstream fingerprints;
  const std::set<std::string> types = {"Pedestrian", "Car", "Cyclist"};
  for (const auto& seq : io::listPointRcnnSequences(root.string())) {
    SCOPED_TRACE("sequence " + seq);
    const fs::path file = out / "cort" / (seq + ".txt");
    const std::string text = testing::readFile(file);
    EXPECT_EQ(text, testing::readFile(out / "one-thread" / (seq + ".txt"))) << "1 vs N threads";

    // Well-formed: parses, frames inside the sequence, one row per id per frame, valid boxes.
    std::int64_t last_frame = 0;
    for (const auto& row : io::readKittiTracks((labels / (seq + ".txt")).string())) last_frame = std::max(last_frame, row.frame);
    const auto rows = io::readKittiTracks(file.string());
    std::set<std::pair<std::int64_t, std::int64_t>> frame_ids;
    std::set<std::int64_t> ids;
    for (const auto& r : rows) {
      EXPECT_GE(r.frame, 0);
      EXPECT_LE(r.frame, last_frame);
      EXPECT_TRUE(frame_ids.insert({r.frame, r.id}).second) << "id " << r.id << " twice in frame " << r.frame;
      EXPECT_TRUE(r.box.isValid());
      EXPECT_EQ(types.count(r.type), 1u) << r.type;
      ids.insert(r.id);
    }
    EXPECT_GT(rows.size(), 0u);
    fingerprints << seq << " rows " << rows.size() << " ids " << ids.size() << " fnv1a " << std::hex
                 << testing::fingerprint(text) << std::dec << "\n";
  }
  const fs::path golden = kSource / "tests" / "golden" / "kitti-dev-pointrcnn.txt";
  if (kUpdate) testing::writeFile(golden, fingerprints.str());
  EXPECT_EQ(fingerprints.str(), testing::readFile(golden)) << "KITTI dev results changed; see " << golden;
}

}  // namespace
}  // namespace cort
