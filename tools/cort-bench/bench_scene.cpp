#include "bench_scene.hpp"

#include <cstdio>
#include <deque>
#include <utility>

#include "cort/tracker/class_names.hpp"

namespace cort::bench {
namespace {

constexpr std::size_t kCachedScenes = 2;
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
  if (classes == 1) return {total};
  const int first = total / 2;
  std::vector<int> counts = balancedCounts(total - first, classes - 1);
  counts.insert(counts.begin(), first);
  return counts;
}

}  // namespace cort::bench
