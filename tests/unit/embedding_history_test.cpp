#include "cort/track/embedding_history.hpp"

#include <vector>

#include <gtest/gtest.h>

namespace cort {
namespace {

TEST(EmbeddingHistory, MaxCosineOverStoredViews) {
  EmbeddingHistory h(3, 2);
  EXPECT_FLOAT_EQ(h.maxCosine(std::vector<float>{1, 0}.data()), 0.0f);  // empty
  const float a[] = {3, 0}, b[] = {0, 5};
  h.push(a);
  h.push(b);
  EXPECT_EQ(h.size(), 2);
  const float q[] = {1, 0};
  EXPECT_FLOAT_EQ(h.maxCosine(q), 1.0f);
  const float diag[] = {0.70710678f, 0.70710678f};
  EXPECT_NEAR(h.maxCosine(diag), 0.70710678f, 1e-6);
}

TEST(EmbeddingHistory, RingBufferForgetsTheOldest) {
  EmbeddingHistory h(2, 2);
  const float a[] = {1, 0}, b[] = {0, 1}, c[] = {-1, 0};
  h.push(a);
  h.push(b);
  h.push(c);  // overwrites a
  EXPECT_EQ(h.size(), 2);
  EXPECT_EQ(h.capacity(), 2);
  EXPECT_FLOAT_EQ(h.maxCosine(a), 0.0f);  // best is b (cos 0), c is -1
  EXPECT_FLOAT_EQ(h.maxCosine(c), 1.0f);
}

TEST(EmbeddingHistory, ZeroVectorMatchesNothing) {
  EmbeddingHistory h(2, 3);
  const float zero[] = {0, 0, 0};
  h.push(zero);
  const float q[] = {1, 0, 0};
  EXPECT_FLOAT_EQ(h.maxCosine(q), 0.0f);
  float out[3];
  normalizeEmbedding(zero, out, 3);
  EXPECT_FLOAT_EQ(out[0], 0.0f);
}

}  // namespace
}  // namespace cort
