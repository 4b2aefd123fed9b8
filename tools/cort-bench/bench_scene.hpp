#pragma once
// The synthetic scenes the tracker benchmarks run on: cort_synth scenes made in-process, with
// 128-d embeddings (a typical re-ID embedding), the last one kept so that the variants of
// one sweep point (threads, dense or sparse), which run back to back, share one scene.

#include <cstdint>
#include <string>
#include <vector>

#include "cort/synth/synthetic_scene.hpp"

namespace cort::bench {

struct SceneShape {
  std::vector<std::string> classes;
  std::vector<int> counts;  // objects per class
  double width = 1920, height = 1080;
  int frames = 300;
  std::uint32_t seed = 1;
};

// The scene for `shape`, generated on first use. Holds the most recent scene only: a
// 10,000-object scene with 128-d embeddings takes about 5 MB per frame.
const synth::Scene& sceneFor(const SceneShape& shape);

// "c00", "c01", ...: classes with no known shape (cort_synth's generic box sizes, 40-120 px).
std::vector<std::string> genericClasses(int count);

// `total` objects over `classes` classes: balanced (as even as possible, the first classes get
// the remainder), or skewed (Zipf: class k of 1..classes gets a share proportional to 1/k, so 6
// objects in 3 classes are the paper's (3,2,1) and 1,000 in 20 classes start 278, 139, 93).
std::vector<int> balancedCounts(int total, int classes);
std::vector<int> skewedCounts(int total, int classes);

}  // namespace cort::bench
