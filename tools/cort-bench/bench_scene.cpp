#include "bench_scene.hpp"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <utility>

#include "cort/tracker/class_names.hpp"

namespace cort::bench {
namespace {

constexpr std::size_t kCachedScenes = 1;  // the variants of a point run back to back
constexpr int kEmbeddingDim = 128;

bool sameShape(const SceneShape& a, const SceneShape& b) {
  return a.classes == b.classes && a.counts == b.counts && a.width == b.width && a.height == b.height &&
         a.frames == b.frames && a.seed == b.seed;
}

}  // namespace

const synth::Scene& sceneFor(const SceneShape& shape) {
  static std::deque<std::pair<SceneShape, synth::Scene>> cache;
  for (const auto& entry : cache) {
    if (sameShape(entry.first, shape)) return entry.second;
  }
  if (cache.size() == kCachedScenes) cache.pop_front();
  synth::SceneSpec spec;
  spec.objects_per_class = shape.counts;
  spec.frames = shape.frames;
  spec.width = shape.width;
  spec.height = shape.height;
  spec.embedding_dim = kEmbeddingDim;
  spec.seed = shape.seed;
  cache.emplace_back(shape, synth::generateScene(spec, ClassNames(shape.classes)));
  return cache.back().second;
}

std::vector<std::string> genericClasses(int count) {
  std::vector<std::string> names;
  for (int c = 0; c < count; ++c) {
    char name[16];
    std::snprintf(name, sizeof name, "c%02d", c);
    names.emplace_back(name);
  }
  return names;
}

std::vector<int> balancedCounts(int total, int classes) {
  std::vector<int> counts(static_cast<std::size_t>(classes), total / classes);
  for (int c = 0; c < total % classes; ++c) ++counts[static_cast<std::size_t>(c)];
  return counts;
}

std::vector<int> skewedCounts(int total, int classes) {
  // Zipf: class k (from 1) weighs 1/k. Largest remainder rounding, ties to the lower class.
  double weights = 0.0;
  for (int k = 1; k <= classes; ++k) weights += 1.0 / k;
  std::vector<int> counts(static_cast<std::size_t>(classes));
  std::vector<std::pair<double, int>> remainders;
  int given = 0;
  for (int k = 1; k <= classes; ++k) {
    const double share = total * (1.0 / k) / weights;
    counts[static_cast<std::size_t>(k - 1)] = static_cast<int>(share);
    given += static_cast<int>(share);
    remainders.emplace_back(-(share - static_cast<int>(share)), k - 1);
  }
  std::sort(remainders.begin(), remainders.end());
  for (int i = 0; i < total - given; ++i) ++counts[static_cast<std::size_t>(remainders[static_cast<std::size_t>(i)].second)];
  return counts;
}

}  // namespace cort::bench
