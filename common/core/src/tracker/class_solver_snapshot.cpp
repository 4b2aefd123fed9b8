// ClassSolver::snapshot and restore (group_snapshot.hpp): the solver's state between frames as
// plain values, and back, exactly.

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "cort/tracker/class_solver.hpp"

namespace cort {

namespace {

template <std::size_t N, typename Matrix>
std::array<double, N> toArray(const Matrix& m) {
  std::array<double, N> out{};
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) out[static_cast<std::size_t>(r * m.cols() + c)] = m(r, c);
  return out;
}

template <typename Matrix, std::size_t N>
Matrix fromArray(const std::array<double, N>& a) {
  Matrix m;
  for (Eigen::Index r = 0; r < m.rows(); ++r)
    for (Eigen::Index c = 0; c < m.cols(); ++c) m(r, c) = a[static_cast<std::size_t>(r * m.cols() + c)];
  return m;
}

template <std::size_t N>
bool allFinite(const std::array<double, N>& a) {
  for (double v : a)
    if (!std::isfinite(v)) return false;
  return true;
}

TrackSnapshot snapshotOf(const Track& t) {
  TrackSnapshot s;
  s.local_id = t.local_id;
  s.state = toArray<8>(t.filter.state());
  s.covariance = toArray<64>(t.filter.covariance());
  s.observed_state = toArray<8>(t.last_observed.state());
  s.observed_covariance = toArray<64>(t.last_observed.covariance());
  s.lifecycle = t.lifecycle.state();
  s.in_counter = t.lifecycle.inCounter();
  s.age = t.lifecycle.age();
  s.hits = t.lifecycle.hits();
  s.misses = t.lifecycle.misses();
  s.votes = t.vote.votes();
  const EmbeddingHistory::Rows& rows = t.appearance.rows();
  s.embedding_capacity = static_cast<int>(rows.rows());
  s.embedding_dimension = static_cast<int>(rows.cols());
  s.embedding_size = t.appearance.size();
  s.embedding_next = t.appearance.next();
  // Rows past the filled ones are never read and hold whatever the allocation held: zeros here.
  // (Filling goes from row 0 until the ring wraps, so the filled rows are the first `size`.)
  s.embeddings.assign(static_cast<std::size_t>(rows.size()), 0.0f);
  std::copy(rows.data(), rows.data() + static_cast<std::ptrdiff_t>(t.appearance.size()) * rows.cols(),
            s.embeddings.begin());
  s.last_detection = t.last_detection;
  s.last_score = t.last_score;
  return s;
}

}  // namespace

GroupSnapshot ClassSolver::snapshot() const {
  if (mid_frame_) throw std::logic_error("ClassSolver::snapshot: mid-frame (after matchFirstStage)");
  GroupSnapshot s;
  s.next_local_id = next_local_id_;
  s.stepped = stepped_;
  s.last_frame = last_frame_;
  s.tracks.reserve(tracks_.size());
  for (const Track& t : tracks_) s.tracks.push_back(snapshotOf(t));
  return s;
}

void ClassSolver::restore(const GroupSnapshot& snapshot) {
  if (mid_frame_) throw std::logic_error("ClassSolver::restore: mid-frame (after matchFirstStage)");
  const std::size_t votes = group_.classes.size() > 1 ? group_.classes.size() : 0;
  std::vector<Track> tracks;
  tracks.reserve(snapshot.tracks.size());
  std::uint64_t previous = 0;
  for (std::size_t k = 0; k < snapshot.tracks.size(); ++k) {
    const TrackSnapshot& s = snapshot.tracks[k];
    const auto refuse = [&](const std::string& what) {
      throw std::invalid_argument("group " + group_.name + " snapshot, track " + std::to_string(k) + " (id " +
                                  std::to_string(s.local_id) + "): " + what);
    };
    if (s.local_id == 0 || s.local_id <= previous || s.local_id >= snapshot.next_local_id)
      refuse("local_id is not ascending, or not below next_local_id " + std::to_string(snapshot.next_local_id));
    previous = s.local_id;
    if (s.lifecycle != TrackState::Tentative && s.lifecycle != TrackState::Effective)
      refuse("lifecycle is neither tentative nor effective");
    if (!allFinite(s.state) || !allFinite(s.covariance) || !allFinite(s.observed_state) ||
        !allFinite(s.observed_covariance))
      refuse("a filter value is not finite");
    if (s.votes.size() != votes) refuse(std::to_string(s.votes.size()) + " votes for a group of " +
                                        std::to_string(group_.classes.size()) + " classes");
    for (double v : s.votes)
      if (!std::isfinite(v)) refuse("a vote is not finite");
    const long long cells = static_cast<long long>(s.embedding_capacity) * s.embedding_dimension;
    if (s.embedding_capacity < 0 || s.embedding_dimension < 0 || cells != static_cast<long long>(s.embeddings.size()) ||
        s.embedding_size < 0 || s.embedding_size > s.embedding_capacity || s.embedding_next < 0 ||
        s.embedding_next >= std::max(s.embedding_capacity, 1))
      refuse("the embedding store is inconsistent (capacity, dimension, size, next and values)");
    for (std::size_t i = 0; i < static_cast<std::size_t>(s.embedding_size) * static_cast<std::size_t>(s.embedding_dimension); ++i)
      if (!std::isfinite(s.embeddings[i])) refuse("an embedding value is not finite");
    if (!std::isfinite(s.last_score)) refuse("last_score is not finite");
    Track t;
    t.local_id = s.local_id;
    t.filter = KalmanBoxFilter(fromArray<KalmanBoxFilter::State>(s.state),
                               fromArray<KalmanBoxFilter::Covariance>(s.covariance), motion_);
    t.last_observed = KalmanBoxFilter(fromArray<KalmanBoxFilter::State>(s.observed_state),
                                      fromArray<KalmanBoxFilter::Covariance>(s.observed_covariance), motion_);
    t.lifecycle = TrackLifecycle(lifecycle_, s.lifecycle, s.in_counter, s.age, s.hits, s.misses);
    t.vote = ClassVote(s.votes);
    t.appearance = EmbeddingHistory(
        Eigen::Map<const EmbeddingHistory::Rows>(s.embeddings.data(), s.embedding_capacity, s.embedding_dimension),
        s.embedding_size, s.embedding_next);
    t.last_detection = s.last_detection;
    t.last_score = s.last_score;
    tracks.push_back(std::move(t));
  }
  tracks_ = std::move(tracks);
  next_local_id_ = snapshot.next_local_id;
  stepped_ = snapshot.stepped;
  last_frame_ = snapshot.last_frame;
  gap_frames_ = 0;
  gap_deleted_.clear();
  reports_.clear();
}

}  // namespace cort
