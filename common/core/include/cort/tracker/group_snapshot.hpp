#pragma once
// GroupSnapshot: all that a ClassSolver carries from one frame to the next, as plain values, so
// that another solver (in another process, after a failover) can go on where this one is:
// restored from it and stepped over the same frames, it reports what this one reports, bit for
// bit, ids included. Taken between frames; a frame's scratch is not in it. The configuration is
// not in it either: restore into a solver of the same group and parameters.

#include <array>
#include <cstdint>
#include <vector>

#include "cort/geometry/box.hpp"
#include "cort/track/track_state.hpp"

namespace cort {

struct TrackSnapshot {
  std::uint64_t local_id = 0;
  // The Kalman filter's state and covariance (row-major), and the same right after the last
  // match (used by reupdate_after_misses).
  std::array<double, 8> state{};
  std::array<double, 64> covariance{};
  std::array<double, 8> observed_state{};
  std::array<double, 64> observed_covariance{};
  TrackState lifecycle = TrackState::Tentative;
  std::uint32_t in_counter = 0, age = 0, hits = 0, misses = 0;
  std::vector<double> votes;  // the class vote, one per class of the group (none for one class)
  // The appearance history as stored: capacity x dimension floats, row-major, with how many rows
  // are filled and which one the next embedding overwrites.
  int embedding_capacity = 0, embedding_dimension = 0, embedding_size = 0, embedding_next = 0;
  std::vector<float> embeddings;
  Box last_detection;
  float last_score = 0.0f;
};

struct GroupSnapshot {
  std::uint64_t next_local_id = 1;
  bool stepped = false;        // a frame was stepped (last_frame is set)
  std::int64_t last_frame = 0;
  std::vector<TrackSnapshot> tracks;  // ascending local id
};

}  // namespace cort
