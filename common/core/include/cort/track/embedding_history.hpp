#pragma once
// The last h appearance embeddings of one track, in a fixed ring buffer.
//
// Stage 2 scores a detection against every stored embedding and keeps the best cosine, so a
// track that was briefly seen from a bad angle still matches its good views. Storage is fixed at
// capacity x dimension when the track is born: a 24-hour track costs what a 1-second one does.

#include <utility>

#include <Eigen/Core>

namespace cort {

class EmbeddingHistory {
 public:
  EmbeddingHistory() = default;
  using Rows = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  EmbeddingHistory(int capacity, int dimension);
  // A history as stored (a restored snapshot): `rows` capacity x dimension, `size` of them
  // filled, `next` the one the next push overwrites.
  EmbeddingHistory(Rows rows, int size, int next) : rows_(std::move(rows)), size_(size), next_(next) {}

  // Stores the L2-normalised copy of `embedding` (length = dimension), overwriting the oldest
  // entry when full. A zero vector is stored as zero and matches nothing.
  void push(const float* embedding);

  // max_k cos(f_k, f) for an already L2-normalised `normalized` (length = dimension); 0 when
  // empty, so the stage-2 cost 1 - max cos is 1.
  float maxCosine(const float* normalized) const;

  int size() const { return size_; }
  int capacity() const { return static_cast<int>(rows_.rows()); }
  int dimension() const { return static_cast<int>(rows_.cols()); }
  bool empty() const { return size_ == 0; }
  const Rows& rows() const { return rows_; }  // as stored (ring order)
  int next() const { return next_; }

 private:
  Rows rows_;
  int size_ = 0;
  int next_ = 0;
};

// Writes the L2-normalised copy of `in` to `out` (both `dimension` long); zero stays zero.
void normalizeEmbedding(const float* in, float* out, int dimension);

}  // namespace cort
