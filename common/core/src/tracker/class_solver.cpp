// The CORT cascade for one class group, frame by frame:
//
//   1. predict   every track one frame ahead (Kalman dead reckoning)
//   2. stage 1   all tracks x all detections, cost 1 - CIoU(prediction, detection), gated
//   3. stage 2   leftover *effective* tracks x leftover detections,
//                cost 1 - max_k cos(f_track_k, f_detection), gated; skipped when the frame has
//                no embeddings (the paper's IoU-only mode) or stage 2 is disabled
//   3b. recovery (optional, off by default) effective tracks still unmatched (and tentative ones,
//                with recovery.tentative) x low-score detections, on the stage-1 metric;
//                low-score detections never start tracks
//   4. lifecycle matched tracks update; unmatched tentative tracks are deleted (they had their
//                one chance in stage 1); unmatched effective tracks count a miss and are deleted
//                at out_patience; leftover detections scoring >= init_score start tentative tracks
//                (effective ones from track.confirm_score up), at rest or, with
//                motion.birth_velocity, moving as the group's established tracks do
//
// Before step 1, missing frame numbers since the last frame are stepped as empty frames
// (bridgeGap): predict and a miss for every track, which is all an empty frame does.
//
// "Detections" in stages 1 and 2 are those scoring at least detection.min_score; the Tracker
// only passes lower ones when recovery is on.
//
// Sparse stages (assignment.sparse, the default, with Jonker-Volgenant): stage 1 and recovery with
// max_cost <= 1 admit only overlapping boxes (every metric is at most IoU), so only the pairs the
// overlap index finds are scored, and the gated pairs are solved by connected components
// (sparse_assignment.hpp); stage 2 the same when stage2.motion_gate bounds it. Same matches as the
// dense matrices.
//
// A large group's work is tasks on the executor (forEachChunk), so one big class uses every core:
// the per-track loops (predict, the matches' Kalman updates and embedding pushes, misses and
// reports), stage 2's embedding rows and cost rows, and the sparse stages' candidate rows and
// components. Each item writes only its own track, row or slot, so the result is the same at any
// thread count. A small group (the paper's 6-12 objects) stays on its solver's own thread.
//
// Stage 2 only sees effective tracks because a tentative track has no appearance history worth
// trusting yet: the paper deletes a tentative track that fails stage 1.

#include "cort/tracker/class_solver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iterator>
#include <string>
#include <utility>

#include "cort/geometry/box_similarity.hpp"
#include "cort/tracker/frame_refused.hpp"

namespace cort {

namespace {

using Clock = std::chrono::steady_clock;

double microsecondsSince(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// Work items of a sparse stage: candidate rows in chunks of at least this many rows, components
// in runs of at least this many cells. Smaller work runs on the solver's own thread, where a
// hand-off to another core would cost more than it saves (a few microseconds).
constexpr int kMinRowsPerChunk = 32;
constexpr int kMinCellsPerTask = 4096;
// Per-track loops (a Kalman predict or update is about 0.1-0.3 us): chunks of at least this many.
constexpr int kMinTracksPerChunk = 48;
// motion.birth_velocity: the tracks whose velocity a birth takes (matched in the birth frame, at
// least this many times: two matches give a velocity, the third confirms it), and how many of them
// make a consensus.
constexpr std::uint32_t kBirthVelocityHits = 3;
constexpr std::size_t kBirthVelocityTracks = 2;

// The median of `values` (reordered), which is not empty: for an even count the upper of the two
// middle values.
double median(std::vector<double>& values) {
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  return *middle;
}

}  // namespace

ClassSolver::ClassSolver(ClassGroup group, const TrackerConfig& config, Executor* executor)
    : group_(std::move(group)),
      stage1_(config.stage1),
      stage2_(config.stage2),
      lifecycle_(config.lifecycle),
      motion_(config.motion),
      output_(config.output),
      recovery_(config.recovery),
      min_score_(config.min_score),
      reupdate_(config.reupdate_after_misses),
      birth_velocity_(config.birth_velocity),
      init_score_(config.init_score),
      limits_(config.limits),
      assignment_kind_(config.assignment.algorithm),
      assignment_(makeAssignmentAlgorithm(config.assignment.algorithm, config.assignment.dummy_margin)),
      sparse_(config.assignment.sparse && config.assignment.algorithm == AssignmentKind::JonkerVolgenant),
      executor_(executor) {
  ClassId max_id = 0;
  for (ClassId id : group_.classes) max_id = std::max(max_id, id);
  position_of_class_.assign(static_cast<std::size_t>(max_id) + 1, -1);
  for (std::size_t i = 0; i < group_.classes.size(); ++i) {
    position_of_class_[static_cast<std::size_t>(group_.classes[i])] = static_cast<ClassId>(i);
  }
}

std::size_t ClassSolver::positionInGroup(ClassId id) const {
  return static_cast<std::size_t>(position_of_class_.at(static_cast<std::size_t>(id)));
}

const std::vector<TrackReport>& ClassSolver::step(const Frame& frame,
                                                  const std::vector<int>& detections) {
  if (!mid_frame_) beginFrame(frame, detections);
  mid_frame_ = false;
  endFrame(frame);
  return reports_;
}

const std::vector<int>* ClassSolver::matchFirstStage(const Frame& frame, const std::vector<int>& detections) {
  beginFrame(frame, detections);
  mid_frame_ = true;
  open_frame_detections_.clear();
  if (stage2_.enabled) {
    for (int j : open_detections_) open_frame_detections_.push_back(high_[static_cast<std::size_t>(j)]);
  }
  return &open_frame_detections_;
}

void ClassSolver::beginFrame(const Frame& frame, const std::vector<int>& detections) {
  checkDetectionCount(limits_, frame.number, detections.size());
  checkCostCells(limits_, assignment_kind_, frame.number, group_.name, tracks_.size(), detections.size());
  for (int d : detections) {
    const ClassId id = frame.detections[static_cast<std::size_t>(d)].class_id;
    if (id < 0 || static_cast<std::size_t>(id) >= position_of_class_.size() ||
        position_of_class_[static_cast<std::size_t>(id)] < 0)
      throw FrameRefused(FrameRefused::Reason::Invalid, frame.number,
                         "frame " + std::to_string(frame.number) + ", detection " + std::to_string(d) + ": class id " +
                             std::to_string(id) + " is not in class group " + group_.name);
  }
  timings_ = StageTimings{};
  auto start = Clock::now();
  bridgeGap(frame.number);
  timings_.tracks = static_cast<int>(tracks_.size());
  timings_.detections = static_cast<int>(detections.size());

  predict();
  high_.clear();
  low_.clear();
  for (int d : detections) {
    (frame.detections[static_cast<std::size_t>(d)].score >= min_score_ ? high_ : low_).push_back(d);
  }
  timings_.predict_us = microsecondsSince(start);

  start = Clock::now();
  matchGeometry(frame, high_);
  timings_.stage1_us = microsecondsSince(start);
}

void ClassSolver::endFrame(const Frame& frame) {
  auto start = Clock::now();
  // Stage 1's matches take their embeddings now (after prepare the frame has them only now).
  // Stage 2 reads only unmatched tracks' histories, so this order changes nothing eagerly.
  forEachChunk(static_cast<int>(tracks_.size()), kMinTracksPerChunk, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Track& t = tracks_[static_cast<std::size_t>(i)];
      if (t.stage == MatchStage::Geometry) pushEmbedding(t, frame, t.detection_index);
    }
  });
  if (stage2_.enabled && frame.hasEmbeddings() && !open_tracks_.empty() &&
      !open_detections_.empty()) {
    matchAppearance(frame, high_);
    timings_.stage2_us = microsecondsSince(start);
  }

  start = Clock::now();
  if (!low_.empty()) recoverWithLowScores(frame);
  finishFrame(frame, high_);
  if (!gap_deleted_.empty()) {
    // The gap's deletions have lower ids than this frame's births, and interleave with the rest.
    const auto middle = static_cast<std::ptrdiff_t>(reports_.size());
    reports_.insert(reports_.end(), gap_deleted_.begin(), gap_deleted_.end());
    std::inplace_merge(reports_.begin(), reports_.begin() + middle, reports_.end(),
                       [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
  }
  timings_.lifecycle_us = microsecondsSince(start);
}

void ClassSolver::bridgeGap(std::int64_t number) {
  gap_frames_ = 0;
  gap_deleted_.clear();
  // (number > last_frame_ first: then last_frame_ + 1 cannot overflow.)
  const bool gap = stepped_ && number > last_frame_ && number != last_frame_ + 1;
  stepped_ = true;
  const std::int64_t previous = std::exchange(last_frame_, number);
  if (!gap || tracks_.empty()) return;
  // number > previous, so the difference fits in 64 unsigned bits even when the subtraction of
  // the signed values would overflow.
  const std::uint64_t missing = static_cast<std::uint64_t>(number) - static_cast<std::uint64_t>(previous) - 1;
  // Every empty frame gives every track a miss, so after out_patience of them none is left:
  // stepping more would change nothing. That bounds the work of any gap.
  const std::uint64_t steps = std::min<std::uint64_t>(missing, static_cast<std::uint64_t>(lifecycle_.out_patience));
  for (std::uint64_t k = 0; k < steps && !tracks_.empty(); ++k) {
    predict();
    for (Track& t : tracks_) {
      t.lifecycle.onMiss();
      if (t.lifecycle.isDeleted()) gap_deleted_.push_back(report(t));
    }
    tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                                 [](const Track& t) { return t.lifecycle.isDeleted(); }),
                  tracks_.end());
    ++gap_frames_;
  }
  // Each step deletes in id order, but a later step may delete a lower id than an earlier one.
  std::sort(gap_deleted_.begin(), gap_deleted_.end(),
            [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
}

int ClassSolver::chunkCount(int count, int min_chunk) const {
  // Only when another thread is idle: while every thread steps a group of its own, a batch
  // would only add its hand-off (and a wait whenever a preempted thread holds one of its tasks).
  const int threads = executor_ != nullptr ? executor_->threads() : 1;
  return threads > 1 && count >= 2 * min_chunk && executor_->hasIdleThread()
             ? std::clamp(count / min_chunk, 1, 4 * threads)
             : 1;
}

template <typename Body>
void ClassSolver::forEachChunk(int count, int min_chunk, const Body& body) {
  const int chunks = chunkCount(count, min_chunk);
  if (chunks <= 1) {
    if (count > 0) body(0, count);
    return;
  }
  executor_->run(chunks, [&](int chunk) {
    body(static_cast<int>(static_cast<long long>(count) * chunk / chunks),
         static_cast<int>(static_cast<long long>(count) * (chunk + 1) / chunks));
  });
}

void ClassSolver::predict() {
  forEachChunk(static_cast<int>(tracks_.size()), kMinTracksPerChunk, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Track& t = tracks_[static_cast<std::size_t>(i)];
      t.filter.predict();
      t.lifecycle.beginFrame();
      t.detection_index = -1;
      t.stage = MatchStage::None;
    }
  });
}

void ClassSolver::matchGeometry(const Frame& frame, const std::vector<int>& detections) {
  const int rows = static_cast<int>(tracks_.size());
  const int cols = static_cast<int>(detections.size());
  detection_taken_.assign(static_cast<std::size_t>(cols), 0);
  open_tracks_.clear();
  open_detections_.clear();

  if (rows > 0 && cols > 0) {
    track_boxes_.clear();
    for (const Track& t : tracks_) track_boxes_.push_back(t.filter.box());
    detection_boxes_.clear();
    for (int d : detections) detection_boxes_.push_back(frame.detections[static_cast<std::size_t>(d)].box);
    const Assignment result = solveBoxes(stage1_.max_cost);
    // Each match updates its own track and marks its own detection.
    forEachChunk(static_cast<int>(result.matches.size()), kMinTracksPerChunk, [&](int begin, int end) {
      for (int m = begin; m < end; ++m) {
        const auto [row, col] = result.matches[static_cast<std::size_t>(m)];
        // The embedding comes in endFrame: with lazy re-ID it is not there yet.
        applyMatch(tracks_[static_cast<std::size_t>(row)], frame, detections[static_cast<std::size_t>(col)],
                   MatchStage::Geometry, /*push_embedding=*/false);
        detection_taken_[static_cast<std::size_t>(col)] = 1;
      }
    });
    timings_.stage1_matches = static_cast<int>(result.matches.size());
  }

  for (int i = 0; i < rows; ++i) {
    const Track& t = tracks_[static_cast<std::size_t>(i)];
    if (t.stage == MatchStage::None && t.lifecycle.isEffective()) open_tracks_.push_back(i);
  }
  for (int j = 0; j < cols; ++j) {
    if (!detection_taken_[static_cast<std::size_t>(j)]) open_detections_.push_back(j);
  }
}

void ClassSolver::matchAppearance(const Frame& frame, const std::vector<int>& detections) {
  // Only detections whose embedding is there take part (lazy re-ID leaves the others absent).
  appearance_cols_.clear();
  for (int j : open_detections_) {
    if (frame.hasEmbedding(static_cast<std::size_t>(detections[static_cast<std::size_t>(j)]))) appearance_cols_.push_back(j);
  }
  if (appearance_cols_.empty()) return;
  const int dim = static_cast<int>(frame.embeddings.cols());
  const int rows = static_cast<int>(open_tracks_.size());
  const int cols = static_cast<int>(appearance_cols_.size());

  normalized_.resize(cols, dim);
  forEachChunk(cols, kMinTracksPerChunk, [&](int begin, int end) {
    for (int j = begin; j < end; ++j) {
      const int det = detections[static_cast<std::size_t>(appearance_cols_[static_cast<std::size_t>(j)])];
      normalizeEmbedding(frame.embeddings.row(det).data(), normalized_.row(j).data(), dim);
    }
  });

  const auto appearanceCost = [&](int i, int j) {
    const EmbeddingHistory& history = tracks_[static_cast<std::size_t>(open_tracks_[static_cast<std::size_t>(i)])].appearance;
    // A history from another model (other dimension) says nothing about this detection.
    const double cosine =
        history.dimension() == dim ? static_cast<double>(history.maxCosine(normalized_.row(j).data())) : 0.0;
    return std::clamp(1.0 - cosine, 0.0, 2.0);
  };
  const bool gated = stage2_.motion_gate > 0.0;
  if (gated) {
    // The gate: the predicted box grown by motion_gate standard deviations of its centre.
    gate_boxes_.clear();
    for (int t : open_tracks_) {
      const KalmanBoxFilter& filter = tracks_[static_cast<std::size_t>(t)].filter;
      const double gx = stage2_.motion_gate * std::sqrt(filter.covariance()(0, 0));
      const double gy = stage2_.motion_gate * std::sqrt(filter.covariance()(1, 1));
      const Box b = filter.box();
      gate_boxes_.push_back({b.x1 - gx, b.y1 - gy, b.x2 + gx, b.y2 + gy});
    }
    detection_boxes_.clear();
    for (int j : appearance_cols_)
      detection_boxes_.push_back(frame.detections[static_cast<std::size_t>(detections[static_cast<std::size_t>(j)])].box);
  }
  Assignment result;
  if (gated && sparse_) {
    overlap_index_.build(detection_boxes_);
    gatherPairs(
        rows, stage2_.max_cost,
        [&](int i, std::vector<int>& found) { overlap_index_.query(gate_boxes_[static_cast<std::size_t>(i)], found); },
        appearanceCost);
    result = components_.solve(pairs_, rows, cols, stage2_.max_cost, executor_, kMinCellsPerTask);
  } else {
    cost_.resize(rows, cols);
    // Rows of at least kMinRowsPerChunk * 32 cells per task (a cell is one cosine per history row).
    forEachChunk(rows, std::max(1, kMinRowsPerChunk * 32 / std::max(cols, 1)), [&](int begin, int end) {
      for (int i = begin; i < end; ++i) {
        for (int j = 0; j < cols; ++j) {
          // Outside the gate: 2, the largest cost, never below stage2.max_cost (at most 2).
          const bool admitted = !gated || overlapsWithArea(gate_boxes_[static_cast<std::size_t>(i)],
                                                           detection_boxes_[static_cast<std::size_t>(j)]);
          cost_(i, j) = admitted ? appearanceCost(i, j) : 2.0;
        }
      }
    });
    result = assignment_->solve(cost_, stage2_.max_cost);
  }
  forEachChunk(static_cast<int>(result.matches.size()), kMinTracksPerChunk, [&](int begin, int end) {
    for (int m = begin; m < end; ++m) {
      const auto [row, col] = result.matches[static_cast<std::size_t>(m)];
      const int position = appearance_cols_[static_cast<std::size_t>(col)];
      const int det = detections[static_cast<std::size_t>(position)];
      applyMatch(tracks_[static_cast<std::size_t>(open_tracks_[static_cast<std::size_t>(row)])], frame, det,
                 MatchStage::Appearance);
      detection_taken_[static_cast<std::size_t>(position)] = 1;
    }
  });
  timings_.stage2_matches = static_cast<int>(result.matches.size());
}

template <typename Candidates, typename Cost>
void ClassSolver::gatherPairs(int rows, double max_cost, const Candidates& candidates, const Cost& cost) {
  const int chunks = chunkCount(rows, kMinRowsPerChunk);
  if (chunk_pairs_.size() < static_cast<std::size_t>(chunks)) chunk_pairs_.resize(static_cast<std::size_t>(chunks));
  const auto gather = [&](int chunk) {
    // Per thread: chunks run on any pool thread.
    thread_local std::vector<int> found;
    std::vector<GatedPair>& out = chunk_pairs_[static_cast<std::size_t>(chunk)];
    out.clear();
    const int end = static_cast<int>(static_cast<long long>(rows) * (chunk + 1) / chunks);
    for (int i = static_cast<int>(static_cast<long long>(rows) * chunk / chunks); i < end; ++i) {
      found.clear();
      candidates(i, found);
      const auto first = static_cast<std::ptrdiff_t>(out.size());
      for (int j : found) {
        const double c = cost(i, j);
        if (c < max_cost) out.push_back({i, j, c});
      }
      // The candidates come in sweep order; the pairs kept go in column order.
      std::sort(out.begin() + first, out.end(), [](const GatedPair& a, const GatedPair& b) { return a.col < b.col; });
    }
  };
  if (chunks > 1) {
    executor_->run(chunks, gather);
  } else {
    gather(0);
  }
  // In chunk order: sorted by (row, col) whatever the chunking.
  pairs_.clear();
  for (int c = 0; c < chunks; ++c)
    pairs_.insert(pairs_.end(), chunk_pairs_[static_cast<std::size_t>(c)].begin(),
                  chunk_pairs_[static_cast<std::size_t>(c)].end());
}

Assignment ClassSolver::solveBoxes(double max_cost) {
  const int rows = static_cast<int>(track_boxes_.size());
  const int cols = static_cast<int>(detection_boxes_.size());
  // Every metric is at most IoU, so with max_cost <= 1 (s > 0) only overlapping boxes pass. GIoU
  // needs max_cost < 1: for boxes that only touch, its penalty can round to a tiny negative value.
  const bool exact = stage1_.metric == BoxMetric::Giou ? max_cost < 1.0 : max_cost <= 1.0;
  if (!sparse_ || !exact) {
    fillBoxCosts(stage1_.metric, track_boxes_, detection_boxes_, cost_);
    return assignment_->solve(cost_, max_cost);
  }
  overlap_index_.build(detection_boxes_);
  const auto candidates = [&](int i, std::vector<int>& found) {
    overlap_index_.query(track_boxes_[static_cast<std::size_t>(i)], found);
  };
  // CIoU and DIoU are at most IoU to the bit (each subtracts non-negative terms from the same
  // iou()), so a pair whose 1 - IoU is not below the gate fails theirs: skip the full metric and
  // return that bound (>= max_cost, so the pair is dropped either way). Not GIoU: its penalty
  // (enclosing - union) / enclosing can round to a tiny negative value.
  const auto iouBound = [&](int i, int j, double& bound) {
    bound = 1.0 - iou(track_boxes_[static_cast<std::size_t>(i)], detection_boxes_[static_cast<std::size_t>(j)]);
    return bound < max_cost;
  };
  if (stage1_.metric == BoxMetric::Ciou) {
    // As fillBoxCosts computes it, to the bit: each box's aspect angle once.
    // (An atan2 each: worth tasks in a large group.)
    detection_angles_.resize(detection_boxes_.size());
    track_angles_.resize(track_boxes_.size());
    forEachChunk(cols + rows, kMinTracksPerChunk * 2, [&](int begin, int end) {
      for (int k = begin; k < end; ++k) {
        if (k < cols) {
          detection_angles_[static_cast<std::size_t>(k)] = aspectAngle(detection_boxes_[static_cast<std::size_t>(k)]);
        } else {
          track_angles_[static_cast<std::size_t>(k - cols)] = aspectAngle(track_boxes_[static_cast<std::size_t>(k - cols)]);
        }
      }
    });
    gatherPairs(rows, max_cost, candidates, [&](int i, int j) {
      double bound = 0.0;
      if (!iouBound(i, j, bound)) return bound;
      return 1.0 - ciou(track_boxes_[static_cast<std::size_t>(i)], detection_boxes_[static_cast<std::size_t>(j)],
                        track_angles_[static_cast<std::size_t>(i)], detection_angles_[static_cast<std::size_t>(j)]);
    });
  } else {
    const bool bounded = stage1_.metric == BoxMetric::Diou;
    gatherPairs(rows, max_cost, candidates, [&](int i, int j) {
      double bound = 0.0;
      if (bounded && !iouBound(i, j, bound)) return bound;
      return 1.0 - similarity(stage1_.metric, track_boxes_[static_cast<std::size_t>(i)],
                              detection_boxes_[static_cast<std::size_t>(j)]);
    });
  }
  return components_.solve(pairs_, rows, cols, max_cost, executor_, kMinCellsPerTask);
}

void ClassSolver::recoverWithLowScores(const Frame& frame) {
  stage_rows_.clear();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Track& t = tracks_[i];
    if (t.stage == MatchStage::None && (t.lifecycle.isEffective() || recovery_.tentative))
      stage_rows_.push_back(static_cast<int>(i));
  }
  if (stage_rows_.empty()) return;
  track_boxes_.clear();
  for (int i : stage_rows_) track_boxes_.push_back(tracks_[static_cast<std::size_t>(i)].filter.box());
  detection_boxes_.clear();
  for (int d : low_) detection_boxes_.push_back(frame.detections[static_cast<std::size_t>(d)].box);
  const Assignment result = solveBoxes(recovery_.max_cost);
  for (const auto& [row, col] : result.matches) {
    applyMatch(tracks_[static_cast<std::size_t>(stage_rows_[static_cast<std::size_t>(row)])], frame,
               low_[static_cast<std::size_t>(col)], MatchStage::Geometry);
  }
  timings_.recovery_matches = static_cast<int>(result.matches.size());
}

void ClassSolver::applyMatch(Track& track, const Frame& frame, int detection, MatchStage stage, bool push_embedding) {
  const Detection& det = frame.detections[static_cast<std::size_t>(detection)];
  const std::uint32_t missed = track.lifecycle.misses();
  if (reupdate_ && missed > 0) {
    // Replay the gap from the last observed state on a straight line to this detection.
    track.filter = track.last_observed;
    for (std::uint32_t k = 1; k <= missed; ++k) {
      const double w = static_cast<double>(k) / static_cast<double>(missed + 1);
      const Box& a = track.last_detection;
      const Box& b = det.box;
      track.filter.predict();
      track.filter.update({a.x1 + w * (b.x1 - a.x1), a.y1 + w * (b.y1 - a.y1), a.x2 + w * (b.x2 - a.x2),
                           a.y2 + w * (b.y2 - a.y2)});
    }
    track.filter.predict();
  }
  track.filter.update(det.box);
  if (reupdate_) track.last_observed = track.filter;
  track.lifecycle.onMatch();
  track.vote.add(positionInGroup(det.class_id), det.score);
  track.last_detection = det.box;
  track.last_score = det.score;
  track.detection_index = detection;
  track.stage = stage;
  if (push_embedding) pushEmbedding(track, frame, detection);
}

void ClassSolver::pushEmbedding(Track& track, const Frame& frame, int detection) {
  // An absent embedding (lazy re-ID did not ask for it) leaves the history as it was.
  if (frame.hasEmbedding(static_cast<std::size_t>(detection))) {
    const int dim = static_cast<int>(frame.embeddings.cols());
    if (track.appearance.dimension() != dim) track.appearance = EmbeddingHistory(stage2_.history, dim);
    track.appearance.push(frame.embeddings.row(detection).data());
  }
}

void ClassSolver::finishFrame(const Frame& frame, const std::vector<int>& detections) {
  reports_.resize(tracks_.size());
  forEachChunk(static_cast<int>(tracks_.size()), kMinTracksPerChunk, [&](int begin, int end) {
    for (int i = begin; i < end; ++i) {
      Track& t = tracks_[static_cast<std::size_t>(i)];
      if (t.stage == MatchStage::None) t.lifecycle.onMiss();
      reports_[static_cast<std::size_t>(i)] = report(t);
    }
  });
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [](const Track& t) { return t.lifecycle.isDeleted(); }),
                tracks_.end());

  // motion.birth_velocity, worked out at the frame's first birth (most frames have none). Births
  // are appended after the tracks it reads, and have no matches yet, so it is the same for all.
  double birth_vx = 0.0, birth_vy = 0.0;
  bool birth_velocity_known = !birth_velocity_;
  for (std::size_t j = 0; j < detections.size(); ++j) {
    if (detection_taken_[j]) continue;
    const int index = detections[j];
    const Detection& det = frame.detections[static_cast<std::size_t>(index)];
    if (det.score < init_score_) continue;
    if (!birth_velocity_known) {
      birth_velocity_known = true;
      birth_vx_.clear();
      birth_vy_.clear();
      for (const Track& t : tracks_) {
        if (t.stage != MatchStage::None && t.lifecycle.hits() >= kBirthVelocityHits) {
          birth_vx_.push_back(t.filter.vx());
          birth_vy_.push_back(t.filter.vy());
        }
      }
      if (birth_vx_.size() >= kBirthVelocityTracks) {
        birth_vx = median(birth_vx_);
        birth_vy = median(birth_vy_);
      }
    }
    Track t;
    t.local_id = next_local_id_++;
    t.filter = KalmanBoxFilter(det.box, motion_, birth_vx, birth_vy);
    if (reupdate_) t.last_observed = t.filter;
    t.lifecycle = TrackLifecycle(lifecycle_, det.score);
    t.vote = ClassVote(group_.classes.size());
    t.vote.add(positionInGroup(det.class_id), det.score);
    t.last_detection = det.box;
    t.last_score = det.score;
    t.detection_index = index;
    t.stage = MatchStage::None;
    // Born without an embedding (IoU-only frame, or absent), the history stays empty and sized
    // on the first embedding a match brings; until then stage 2 scores it cost 1 (no match).
    if (frame.hasEmbedding(static_cast<std::size_t>(index))) {
      t.appearance = EmbeddingHistory(stage2_.history, static_cast<int>(frame.embeddings.cols()));
      t.appearance.push(frame.embeddings.row(index).data());
    }
    reports_.push_back(report(t));
    tracks_.push_back(std::move(t));
  }
}

TrackReport ClassSolver::report(const Track& t) const {
  TrackReport r;
  r.id = t.local_id;
  r.class_id = group_.classes[t.vote.winner()];
  const bool matched = t.detection_index >= 0;
  r.box = (output_.box == ReportedBox::Detection && matched) ? t.last_detection : t.filter.box();
  r.vx = t.filter.vx();
  r.vy = t.filter.vy();
  r.state = t.lifecycle.state();
  r.age = t.lifecycle.age();
  r.hits = t.lifecycle.hits();
  r.misses = t.lifecycle.misses();
  r.detection_index = t.detection_index;
  r.stage = t.stage;
  r.score = t.last_score;
  return r;
}

}  // namespace cort
