#include "cort/track/embedding_history.hpp"

#include <algorithm>
#include <cmath>

namespace cort {

EmbeddingHistory::EmbeddingHistory(int capacity, int dimension)
    : rows_(std::max(capacity, 0), std::max(dimension, 0)) {}

void normalizeEmbedding(const float* in, float* out, int dimension) {
  Eigen::Map<const Eigen::VectorXf> v(in, dimension);
  Eigen::Map<Eigen::VectorXf> o(out, dimension);
  const float norm = v.norm();
  if (norm > 0.0f && std::isfinite(norm)) {
    o = v / norm;
  } else {
    o.setZero();
  }
}

void EmbeddingHistory::push(const float* embedding) {
  if (rows_.rows() == 0) return;
  normalizeEmbedding(embedding, rows_.row(next_).data(), dimension());
  next_ = (next_ + 1) % static_cast<int>(rows_.rows());
  size_ = std::min(size_ + 1, static_cast<int>(rows_.rows()));
}

float EmbeddingHistory::maxCosine(const float* normalized) const {
  if (size_ == 0) return 0.0f;
  Eigen::Map<const Eigen::VectorXf> f(normalized, dimension());
  // Only the first size_ rows are filled until the buffer wraps, and the order does not matter
  // for a maximum.
  return (rows_.topRows(size_) * f).maxCoeff();
}

}  // namespace cort
