#include "cort/reid/embedding_selection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

namespace cort::reid {

std::vector<std::size_t> selectForEmbedding(const std::vector<Detection>& detections, const ClassNames& classes,
                                            const ClassEmbeddingLimits& limits, std::size_t* skipped) {
  std::map<ClassId, std::size_t> limit_of;
  for (const auto& [name, limit] : limits)
    if (const auto id = classes.find(name)) limit_of[*id] = limit;
  std::vector<std::size_t> order(detections.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  if (limit_of.empty()) return order;
  // Highest score first, then detection order: stable_sort keeps equal scores in index order. A
  // NaN score ranks last (as a comparison it would break the sort's ordering).
  const auto rank = [&](std::size_t i) {
    const float s = detections[i].score;
    return std::isnan(s) ? -std::numeric_limits<float>::infinity() : s;
  };
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rank(a) > rank(b); });
  std::map<ClassId, std::size_t> taken;
  std::vector<std::size_t> selected;
  selected.reserve(detections.size());
  for (const std::size_t i : order) {
    const auto limit = limit_of.find(detections[i].class_id);
    if (limit != limit_of.end() && taken[detections[i].class_id]++ >= limit->second) continue;
    selected.push_back(i);
  }
  std::sort(selected.begin(), selected.end());
  if (skipped != nullptr) *skipped += detections.size() - selected.size();
  return selected;
}

}  // namespace cort::reid
