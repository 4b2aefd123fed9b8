// The camera pipeline's processes configured by their YAML files, with cort-reid's onnx backend:
// cort-synth renders a clip, cort-detector (deploy/config/detector/motion.yaml, which publishes
// the images) finds the objects, and cort-reid (a YAML file naming a tiny ONNX model this test
// generates, tests/support/make_reid_models.py) embeds every detection with it. Domain 80.
// Skips, saying so, when /usr/bin/python3 cannot import onnx.

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "integration/child_process.hpp"
#include "integration/dds_pipeline.hpp"
#include "integration/run_command.hpp"

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using namespace cort::testing;

namespace {

constexpr int kFrames = 60;

TEST(ReidOnnxPipeline, ConfiguredDetectorAndOnnxReidEmbedEveryDetection) {
  constexpr int kDomain = 80;
  ShmCleanup cleanup(kDomain);
  const fs::path dir = scratchDir("reid-onnx-pipeline");
  const auto models = runCommand("/usr/bin/python3 " + std::string(CORT_SOURCE_DIR) +
                                 "/tests/support/make_reid_models.py " + dir.string());
  if (models.exit_code != 0) GTEST_SKIP() << "/usr/bin/python3 cannot import onnx (Debian python3-onnx): no test models";
  const auto synth = runCommand(std::string(CORT_SYNTH_BIN) + " --preset mix-2-2-2 --frames " + std::to_string(kFrames) +
                                " --width 640 --height 240 --render png --occlusion-rate 0 --fp-rate 0 --output " +
                                (dir / "clip").string());
  ASSERT_EQ(synth.exit_code, 0) << synth.output;
  std::ofstream(dir / "reid.yaml") << "backend: onnx\nonnx:\n  model: " << (dir / "gap_matmul.onnx").string()
                                   << "\n  input_size: [32, 64]\n  batch: 8\n";

  ChildProcess reid(std::string(CORT_REID_BIN) + " -c " + (dir / "reid.yaml").string() + " --frames " +
                        std::to_string(kFrames) + domainArg(kDomain) + statsArg(dir / "reid.json"),
                    dir / "reid.log");
  const auto detector = runCommand(std::string(CORT_DETECTOR_BIN) + " -q -c " + std::string(CORT_SOURCE_DIR) +
                                   "/deploy/config/detector/motion.yaml --set classes=synthetic --stream clip "
                                   "--wait-subscribers 1 --wait-timeout 30 " + (dir / "clip" / "img1").string() +
                                   domainArg(kDomain) + statsArg(dir / "detector.json"));
  ASSERT_EQ(detector.exit_code, 0) << detector.output;
  ASSERT_EQ(reid.wait(60s), 0) << reid.log();

  const auto detected = readStats(dir / "detector.json");
  const auto embedded = readStats(dir / "reid.json");
  EXPECT_EQ(count(detected, "images"), static_cast<std::uint64_t>(kFrames));
  EXPECT_GT(count(detected, "detections"), 0u);
  EXPECT_EQ(count(embedded, "frames"), static_cast<std::uint64_t>(kFrames)) << embedded.dump();
  EXPECT_EQ(count(embedded, "embeddings"), count(detected, "detections"));
  EXPECT_EQ(count(embedded, "unjoined"), 0u);
  EXPECT_NE(reid.log().find("model onnx:gap_matmul.onnx (4 dimensions)"), std::string::npos) << reid.log();
  std::cout << "cort-reid onnx (gap_matmul, 32x64): " << embedded["embed_ms"].get<double>() << " ms per frame, "
            << static_cast<double>(count(embedded, "embeddings")) / kFrames << " crops per frame\n";
}

TEST(ReidOnnxPipeline, AModelWithAWrongOutputShapeStopsCortReidNamingIt) {
  const fs::path dir = scratchDir("reid-onnx-bad");
  const auto models = runCommand("/usr/bin/python3 " + std::string(CORT_SOURCE_DIR) +
                                 "/tests/support/make_reid_models.py " + dir.string());
  if (models.exit_code != 0) GTEST_SKIP() << "/usr/bin/python3 cannot import onnx (Debian python3-onnx): no test models";
  const std::string model = (dir / "bad_shape.onnx").string();
  const auto r = runCommand(std::string(CORT_REID_BIN) + " -q --set backend=onnx --set onnx.model=" + model +
                            " --set onnx.input_size=[16,32]" + domainArg(81));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find(model + ": the model's output [1, 3, 512] is not an embedding"), std::string::npos) << r.output;
  const auto missing = runCommand(std::string(CORT_REID_BIN) + " -q --set backend=onnx" + domainArg(81));
  EXPECT_EQ(missing.exit_code, 1) << missing.output;
  EXPECT_NE(missing.output.find("backend onnx needs onnx.model"), std::string::npos) << missing.output;
}

}  // namespace
