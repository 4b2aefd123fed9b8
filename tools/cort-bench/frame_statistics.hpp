#pragma once
// Per-frame statistics of a tracker benchmark: the mean and standard deviation over the timed
// frames of each stage's time (StageTimings, summed over the groups), of the per-group phase's
// wall time and of the whole step, written as Google Benchmark counters. Google Benchmark's own
// time is the mean per iteration (one iteration = one frame); the standard deviations here are
// over frames, as in the paper's table, not over repetitions.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "cort/tracker/tracker.hpp"

namespace cort::bench {

// Welford's running mean and variance: one pass, no stored samples.
class RunningStatistic {
 public:
  void add(double x) {
    ++count_;
    const double delta = x - mean_;
    mean_ += delta / static_cast<double>(count_);
    m2_ += delta * (x - mean_);
  }
  double mean() const { return mean_; }
  // Sample standard deviation; 0 for fewer than two samples.
  double sd() const { return count_ > 1 ? std::sqrt(m2_ / static_cast<double>(count_ - 1)) : 0.0; }
  long count() const { return count_; }

 private:
  long count_ = 0;
  double mean_ = 0.0, m2_ = 0.0;
};

class FrameStatistics {
 public:
  void add(const FrameResult& r) {
    predict_.add(r.timings.predict_us);
    stage1_.add(r.timings.stage1_us);
    stage2_.add(r.timings.stage2_us);
    lifecycle_.add(r.timings.lifecycle_us);
    match_.add(r.timings.stage1_us + r.timings.stage2_us);
    match_wall_.add(r.match_wall_us);
    step_.add(r.total_us);
    if (step_samples_.size() < kMaxSamples) step_samples_.push_back(r.total_us);
    detections_.add(r.timings.detections);
    tracks_.add(r.timings.tracks);
  }

  // Counters (microseconds): predict_us, stage1_us, stage2_us, lifecycle_us (summed over the
  // groups: CPU time, which 2 threads do not shorten), match_us (stage 1 + stage 2: what the
  // paper's table times), match_wall_us (the per-group phase's wall time: what parallelism
  // shortens), step_us (the whole Tracker::step), each with a *_sd_us; dets_per_frame and
  // tracks_per_frame; step_p50_us and step_p99_us (of the first kMaxSamples frames), which a
  // preempted frame on a busy machine moves less than it moves the standard deviation.
  void writeCounters(benchmark::State& state) {
    put(state, "predict", predict_);
    put(state, "stage1", stage1_);
    put(state, "stage2", stage2_);
    put(state, "lifecycle", lifecycle_);
    put(state, "match", match_);
    put(state, "match_wall", match_wall_);
    put(state, "step", step_);
    state.counters["dets_per_frame"] = detections_.mean();
    state.counters["tracks_per_frame"] = tracks_.mean();
    state.counters["step_p50_us"] = quantile(0.50);
    state.counters["step_p99_us"] = quantile(0.99);
  }

 private:
  static constexpr std::size_t kMaxSamples = 1 << 20;  // 8 MiB: bounded however long the run

  double quantile(double q) {
    if (step_samples_.empty()) return 0.0;
    const auto k = static_cast<std::size_t>(q * static_cast<double>(step_samples_.size() - 1));
    std::nth_element(step_samples_.begin(), step_samples_.begin() + static_cast<std::ptrdiff_t>(k),
                     step_samples_.end());
    return step_samples_[k];
  }

  static void put(benchmark::State& state, const std::string& name, const RunningStatistic& s) {
    state.counters[name + "_us"] = s.mean();
    state.counters[name + "_sd_us"] = s.sd();
  }

  RunningStatistic predict_, stage1_, stage2_, lifecycle_, match_, match_wall_, step_, detections_, tracks_;
  std::vector<double> step_samples_;
};

}  // namespace cort::bench
