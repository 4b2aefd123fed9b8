#include "cort/tracker/tracker.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "cort/geometry/box_check.hpp"
#include "cort/tracker/frame_refused.hpp"

namespace cort {

namespace {
using Clock = std::chrono::steady_clock;

double microseconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

std::string where(const Frame& frame, std::size_t detection) {
  return "frame " + std::to_string(frame.number) + ", detection " + std::to_string(detection);
}

// Whether every value of the matrix is finite, in one vectorised pass: x * 0 is 0 for a finite x
// and NaN for an infinite or NaN one, and a sum with a NaN in it is NaN. (Eigen's allFinite()
// compares value by value; over a frame of 900 x 128 values that was 5% of the tracker's time.)
bool allFinite(const EmbeddingMatrix& m, Eigen::Index first_row, Eigen::Index rows) {
  return rows == 0 || (m.middleRows(first_row, rows).array() * 0.0f).sum() == 0.0f;
}
bool allFinite(const EmbeddingMatrix& m) { return allFinite(m, 0, m.rows()); }

// Sorts `tracks` by id. They come as runs (ending at `run_ends`, ascending), each normally
// sorted already: a group reports its tracks in local id order, which is the order their global
// ids were handed out in. Sorted runs are merged in one pass (a sort was 2% of a 3 x 300 frame,
// all of it on one thread); a run out of order (a remote backend's, say) falls back to the sort.
void sortById(std::vector<TrackReport>& tracks, const std::vector<std::size_t>& run_ends,
              std::vector<TrackReport>& merged, std::vector<std::pair<std::uint64_t, std::size_t>>& heads) {
  const auto by_id = [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; };
  std::size_t begin = 0;
  for (const std::size_t end : run_ends) {
    if (!std::is_sorted(tracks.begin() + static_cast<std::ptrdiff_t>(begin),
                        tracks.begin() + static_cast<std::ptrdiff_t>(end), by_id)) {
      std::sort(tracks.begin(), tracks.end(), by_id);
      return;
    }
    begin = end;
  }
  // A min-heap of the runs' next ids: (id, position); a run's end is the next run's start.
  heads.clear();
  begin = 0;
  for (const std::size_t end : run_ends) {
    if (end > begin) heads.emplace_back(tracks[begin].id, begin);
    begin = end;
  }
  if (heads.size() <= 1) return;
  const auto later = [](const auto& a, const auto& b) { return a.first > b.first; };
  std::make_heap(heads.begin(), heads.end(), later);
  merged.clear();
  merged.reserve(tracks.size());
  while (!heads.empty()) {
    std::pop_heap(heads.begin(), heads.end(), later);
    const std::size_t at = heads.back().second;
    merged.push_back(tracks[at]);
    const std::size_t end = *std::upper_bound(run_ends.begin(), run_ends.end(), at);
    if (at + 1 < end) {
      heads.back() = {tracks[at + 1].id, at + 1};
      std::push_heap(heads.begin(), heads.end(), later);
    } else {
      heads.pop_back();
    }
  }
  tracks.swap(merged);
}

// From this many values on, the check is split in row ranges on the executor. It is then also
// the frame's first batch: a worker asleep since the last frame wakes (tens of microseconds on a
// virtual machine) while this thread checks, instead of after the groups are handed out.
constexpr Eigen::Index kParallelCheckValues = 32768;
}  // namespace

bool isReported(const TrackReport& track, const OutputParams& output) {
  switch (track.state) {
    case TrackState::Deleted: return false;
    case TrackState::Tentative: return output.tentative;
    case TrackState::Effective: return track.misses == 0 || output.dead_reckoned;
  }
  return false;
}

Tracker::Tracker(const TrackerConfig& config) : Tracker(config, static_cast<Executor*>(nullptr)) {}

Tracker::Tracker(const TrackerConfig& config, Executor& executor) : Tracker(config, &executor) {}

Tracker::Tracker(const TrackerConfig& config, Executor* executor)
    : config_((validate(config), config)), classes_(config_.classes), groups_(makeClassGroups(config_, classes_)) {
  if (executor == nullptr) {
    // One thread per group at most, or per core when there are fewer groups: a large group's
    // sparse stages split into work items (ClassSolver), which need no more than the cores.
    own_pool_ = std::make_unique<WorkerPool>(std::min<int>(
        resolveThreadCount(config_.threads), std::max<int>(static_cast<int>(groups_.size()), resolveThreadCount(0))));
    executor = own_pool_.get();
  }
  executor_ = executor;
  // Each group's solver runs with the group's own parameters (its overrides applied).
  for (std::size_t g = 0; g < groups_.size(); ++g) {
    const TrackerConfig group_config = groupConfig(config_, groups_.groups()[g]);
    lowest_scores_.push_back(lowestSolvedScore(group_config));
    uses_embeddings_.push_back(group_config.stage2.enabled ? 1 : 0);
    solvers_.push_back(makeLocalSolver(g));
  }
  reports_.resize(groups_.size(), nullptr);
  removed_.resize(groups_.size());
  removed_pending_.resize(groups_.size(), 0);
  ids_.resize(groups_.size());
  known_ids_.resize(groups_.size());
  group_detections_.resize(groups_.size());
}

std::size_t Tracker::trackCount() const {
  std::size_t n = 0;
  for (const auto& s : solvers_) n += s->trackCount();
  return n;
}

const ClassGroup& Tracker::group(std::size_t group) const {
  if (group >= groups_.size()) throw std::out_of_range("class group " + std::to_string(group) + " does not exist");
  return groups_.groups()[group];
}

std::unique_ptr<ClassSolver> Tracker::makeLocalSolver(std::size_t g) const {
  return std::make_unique<ClassSolver>(group(g), groupConfig(config_, group(g)), executor_);
}

void Tracker::replaceGroupSolver(std::size_t g, std::unique_ptr<GroupSolver> solver) {
  group(g);  // range check
  if (!solver) throw std::invalid_argument("replaceGroupSolver: null solver");
  if (!in_flight_.empty()) throw std::logic_error("replaceGroupSolver: frames are in flight (collect them first)");
  // The old solver's live tracks end with it (its last reports are readable until it goes).
  if (reports_[g] != nullptr) {
    for (const TrackReport& r : *reports_[g])
      if (r.state != TrackState::Deleted) removed_[g].push_back(r);
  }
  removed_pending_[g] = 1;
  solvers_[g] = std::move(solver);
  reports_[g] = nullptr;
}

void Tracker::retire(std::size_t g, const std::vector<TrackReport>& ended) {
  const auto& ids = ids_[g];
  for (const TrackReport& r : ended) {
    const auto it = std::lower_bound(ids.begin(), ids.end(), std::make_pair(r.id, std::uint64_t{0}));
    if (it == ids.end() || it->first != r.id) continue;  // never reported: nothing to end
    result_.tracks.push_back(cort::ended(r));
    result_.tracks.back().id = it->second;
  }
  ids_[g].clear();  // the next backend's local ids are new tracks, whatever their values
}

void Tracker::validateDetections(const Frame& frame) const {
  const auto refuse = [&](const std::string& message) {
    throw FrameRefused(FrameRefused::Reason::Invalid, frame.number, message);
  };
  checkDetectionCount(config_.limits, frame.number, frame.detections.size());
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    const Detection& d = frame.detections[i];
    if (d.class_id < 0 || static_cast<std::size_t>(d.class_id) >= classes_.size()) {
      refuse(where(frame, i) + ": class id " + std::to_string(d.class_id) + " is not one of the " +
             std::to_string(classes_.size()) + " configured classes");
    }
    if (const auto problem = findBoxProblem(d.box)) refuse(where(frame, i) + ": " + problem->describe("box"));
    if (!std::isfinite(d.score)) refuse(where(frame, i) + ": score is not finite");
  }
}

void Tracker::validateEmbeddings(const Frame& frame) const {
  const auto refuse = [&](const std::string& message) {
    throw FrameRefused(FrameRefused::Reason::Invalid, frame.number, "frame " + std::to_string(frame.number) + ": " + message);
  };
  if (!frame.embedded.empty() && frame.embedded.size() != frame.detections.size()) {
    refuse("an embedding presence mask of " + std::to_string(frame.embedded.size()) + " entries for " +
           std::to_string(frame.detections.size()) + " detections");
  }
  if (!frame.hasEmbeddings()) return;
  if (static_cast<std::size_t>(frame.embeddings.rows()) != frame.detections.size()) {
    refuse(std::to_string(frame.embeddings.rows()) + " embeddings for " + std::to_string(frame.detections.size()) +
           " detections");
  }
  // Every row finite: whatever the mask says, none is refused. Else the rows one by one.
  const Eigen::Index rows = frame.embeddings.rows();
  const int chunks = frame.embeddings.size() >= kParallelCheckValues ? executor_->threads() : 1;
  if (chunks > 1) {
    std::atomic<bool> finite{true};
    executor_->run(chunks, [&](int c) {
      const Eigen::Index first = rows * c / chunks, end = rows * (c + 1) / chunks;
      if (!allFinite(frame.embeddings, first, end - first)) finite.store(false, std::memory_order_relaxed);
    });
    if (finite.load()) return;
  } else if (allFinite(frame.embeddings)) {
    return;
  }
  if (frame.embedded.empty()) refuse("an embedding has a NaN or infinite value");
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {  // absent rows are never read
    if (frame.embedded[i] && !frame.embeddings.row(static_cast<Eigen::Index>(i)).allFinite())
      refuse("an embedding has a NaN or infinite value");
  }
}

const Frame& Tracker::usableAfterPrepare(const Frame& frame) {
  result_.invalid_embeddings = 0;
  const bool mask_fits = frame.embedded.empty() || frame.embedded.size() == frame.detections.size();
  const bool rows_fit =
      !frame.hasEmbeddings() || static_cast<std::size_t>(frame.embeddings.rows()) == frame.detections.size();
  if (!mask_fits || !rows_fit) {
    // Nothing can say which row is whose: the frame goes on IoU-only.
    sanitized_.number = frame.number;
    sanitized_.detections = frame.detections;
    sanitized_.embeddings.resize(0, 0);
    sanitized_.embedded.clear();
    result_.invalid_embeddings = static_cast<int>(frame.embeddings.rows());
    return sanitized_;
  }
  if (!frame.hasEmbeddings() || allFinite(frame.embeddings)) return frame;
  int invalid = 0;
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    if (frame.hasEmbedding(i) && !frame.embeddings.row(static_cast<Eigen::Index>(i)).allFinite()) ++invalid;
  }
  if (invalid == 0) return frame;
  sanitized_ = frame;
  if (sanitized_.embedded.empty()) sanitized_.embedded.assign(frame.detections.size(), 1);
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    if (!frame.embeddings.row(static_cast<Eigen::Index>(i)).allFinite()) sanitized_.embedded[i] = 0;
  }
  result_.invalid_embeddings = invalid;
  return sanitized_;
}

void Tracker::split(const Frame& frame, const std::vector<std::size_t>& tracks,
                    std::vector<std::vector<int>>& detections, int& ignored) const {
  detections.resize(solvers_.size());
  for (auto& d : detections) d.clear();
  ignored = 0;
  // Low scorers reach the solvers only as recovery candidates; ClassSolver splits them off.
  for (std::size_t i = 0; i < frame.detections.size(); ++i) {
    const Detection& d = frame.detections[i];
    const auto g = static_cast<std::size_t>(groups_.groupOf(d.class_id));
    if (d.score < lowest_scores_[g]) {
      ++ignored;
      continue;
    }
    detections[g].push_back(static_cast<int>(i));
  }
  // Every group's sub-problem within limits.max_cost_cells, or nothing is stepped at all.
  for (std::size_t g = 0; g < solvers_.size(); ++g) {
    checkCostCells(config_.limits, config_.assignment.algorithm, frame.number, groups_.groups()[g].name, tracks[g],
                   detections[g].size());
  }
}

int Tracker::splitByGroup(const Frame& frame) {
  tracks_scratch_.resize(solvers_.size());
  for (std::size_t g = 0; g < solvers_.size(); ++g) tracks_scratch_[g] = solvers_[g]->trackCount();
  int ignored = 0;
  split(frame, tracks_scratch_, group_detections_, ignored);
  return ignored;
}

std::size_t Tracker::findActiveGroups() {
  // Only groups with tracks or detections have work; an idle group is not worth a task (and
  // with one busy group the executor runs it inline, with no thread hand-off at all).
  active_.clear();
  std::size_t pairs = 0;
  for (std::size_t g = 0; g < solvers_.size(); ++g) {
    const std::size_t tracks = solvers_[g]->trackCount(), dets = group_detections_[g].size();
    if (tracks == 0 && dets == 0) continue;
    active_.push_back(static_cast<int>(g));
    pairs += (tracks + 1) * (dets + 1);
  }
  return pairs;
}

const std::vector<int>& Tracker::prepare(const Frame& frame, EmbeddingNeed need) {
  const auto start = Clock::now();
  // As in step(): everything that can refuse the frame first. A second prepare() without a
  // step() is refused too: its solvers are mid-frame.
  if (prepared_) throw std::logic_error("Tracker::prepare: frame " + std::to_string(prepared_frame_) + " is prepared and not stepped yet");
  if (!in_flight_.empty()) throw std::logic_error("Tracker::prepare: frames are in flight (collect them first)");
  validateDetections(frame);
  prepared_ignored_ = splitByGroup(frame);
  prepared_pairs_ = findActiveGroups();
  open_.assign(active_.size(), nullptr);
  const auto first_stage = [&](int task) {
    const auto g = static_cast<std::size_t>(active_[static_cast<std::size_t>(task)]);
    open_[static_cast<std::size_t>(task)] = solvers_[g]->matchFirstStage(frame, group_detections_[g]);
  };
  const auto match_start = Clock::now();
  if (prepared_pairs_ >= static_cast<std::size_t>(config_.parallel_min_pairs)) {
    executor_->run(static_cast<int>(active_.size()), first_stage);
  } else {
    for (std::size_t task = 0; task < active_.size(); ++task) first_stage(static_cast<int>(task));
  }
  prepare_match_us_ = microseconds(match_start, Clock::now());
  prepared_ = true;
  prepared_frame_ = frame.number;

  needed_.clear();
  for (std::size_t task = 0; task < active_.size(); ++task) {
    const auto g = static_cast<std::size_t>(active_[task]);
    if (!uses_embeddings_[g]) continue;  // stage 2 off: its embeddings would never be read
    const std::vector<int>* open = open_[task];
    const std::vector<int>& wanted = (need == EmbeddingNeed::All || open == nullptr) ? group_detections_[g] : *open;
    needed_.insert(needed_.end(), wanted.begin(), wanted.end());
  }
  std::sort(needed_.begin(), needed_.end());
  prepare_us_ = microseconds(start, Clock::now());
  return needed_;
}

void Tracker::setMaxInFlight(std::size_t depth) {
  if (depth < 1 || depth > kMaxInFlight)
    throw std::invalid_argument("Tracker: a pipeline depth of " + std::to_string(depth) + " frames (1 to " +
                                std::to_string(kMaxInFlight) + ")");
  max_in_flight_ = depth;
}

bool Tracker::submit(const Frame& frame) {
  const auto start = Clock::now();
  if (prepared_) throw std::logic_error("Tracker::submit: frame " + std::to_string(prepared_frame_) + " is prepared and not stepped yet");
  if (in_flight_.size() >= max_in_flight_) return false;
  // Everything that can refuse the frame comes first: until it has passed, nothing has changed.
  validateDetections(frame);
  validateEmbeddings(frame);
  // A group's tracks when this frame reaches it: those after the last collected frame, plus at
  // most one new track per detection of each frame in flight. Exact with nothing in flight.
  tracks_scratch_.resize(solvers_.size());
  for (std::size_t g = 0; g < solvers_.size(); ++g) tracks_scratch_[g] = solvers_[g]->trackCount();
  for (const InFlight& f : in_flight_)
    for (int g : f.active) tracks_scratch_[static_cast<std::size_t>(g)] += f.detections[static_cast<std::size_t>(g)].size();
  InFlight slot;
  if (!spare_.empty()) {
    slot = std::move(spare_.back());
    spare_.pop_back();
  }
  try {
    split(frame, tracks_scratch_, slot.detections, slot.ignored);
  } catch (const FrameRefused&) {
    spare_.push_back(std::move(slot));
    if (!in_flight_.empty()) return false;  // over the limit with the bound: decide on the exact counts
    throw;
  }
  // Active: the groups with tracks or detections. With frames in flight the bound may count a
  // group whose tracks all end before this frame: it is stepped with nothing, which changes nothing.
  slot.active.clear();
  slot.pairs = 0;
  for (std::size_t g = 0; g < solvers_.size(); ++g) {
    const std::size_t tracks = tracks_scratch_[g], dets = slot.detections[g].size();
    if (tracks == 0 && dets == 0) continue;
    slot.active.push_back(static_cast<int>(g));
    slot.pairs += (tracks + 1) * (dets + 1);
  }
  slot.frame = &frame;
  for (int g : slot.active) {
    const auto group = static_cast<std::size_t>(g);
    solvers_[group]->submit(frame, slot.detections[group]);
  }
  slot.submit_us = microseconds(start, Clock::now());
  in_flight_.push_back(std::move(slot));
  return true;
}

const FrameResult& Tracker::collect() {
  if (in_flight_.empty()) throw std::logic_error("Tracker::collect: no frame in flight");
  const auto start = Clock::now();
  InFlight& f = in_flight_.front();
  // Every group's submitted frames go out before any group waits for its answer: the groups'
  // waits overlap, and a remote one sends the frames queued since the last collect() at once.
  for (auto& solver : solvers_) solver->flush();
  result_.ignored_detections = f.ignored;
  result_.invalid_embeddings = 0;
  // Pipelined (depth > 1), the groups step on this thread: the remote answers have mostly come
  // by now, and handing each group to the pool would cost more wake-ups than it saves.
  finish(*f.frame, f.detections, f.active, max_in_flight_ > 1 ? 0 : f.pairs);
  result_.total_us = microseconds(start, Clock::now()) + f.submit_us;
  spare_.push_back(std::move(f));
  in_flight_.pop_front();
  return result_;
}

const FrameResult& Tracker::step(const Frame& given) {
  if (!in_flight_.empty()) throw std::logic_error("Tracker::step: frames are in flight (collect them first)");
  if (!prepared_) {
    submit(given);  // with nothing in flight it takes the frame or throws
    return collect();
  }
  const auto start = Clock::now();
  if (given.number != prepared_frame_)
    throw std::logic_error("Tracker::step: frame " + std::to_string(given.number) + " is not the prepared frame " +
                           std::to_string(prepared_frame_));
  const Frame& frame = usableAfterPrepare(given);
  prepared_ = false;
  result_.ignored_detections = prepared_ignored_;
  // After prepare() the active groups are prepare()'s: a group mid-frame must finish it even if
  // its gap deleted every track. A solver that did not split its step (prepare() got null from
  // it) starts its frame now.
  for (std::size_t task = 0; task < active_.size(); ++task) {
    if (open_[task] != nullptr) continue;
    const auto g = static_cast<std::size_t>(active_[task]);
    solvers_[g]->submit(frame, group_detections_[g]);
  }
  for (auto& solver : solvers_) solver->flush();
  finish(frame, group_detections_, active_, prepared_pairs_);
  result_.match_wall_us += prepare_match_us_;
  result_.total_us = microseconds(start, Clock::now()) + prepare_us_;
  return result_;
}

void Tracker::finish(const Frame& frame, const std::vector<std::vector<int>>& detections,
                     const std::vector<int>& active, std::size_t pairs) {
  result_.frame = frame.number;
  result_.tracks.clear();
  result_.timings = StageTimings{};

  run_ends_.clear();
  for (std::size_t g = 0; g < removed_pending_.size(); ++g) {
    if (!removed_pending_[g]) continue;
    retire(g, removed_[g]);
    run_ends_.push_back(result_.tracks.size());
    removed_[g].clear();
    removed_pending_[g] = 0;
  }

  const auto solve = [&](int task) {
    const auto g = static_cast<std::size_t>(active[static_cast<std::size_t>(task)]);
    reports_[g] = &solvers_[g]->step(frame, detections[g]);
    // The id map's lookups, on the group's thread (ids_[g] is the group's own): the serial merge
    // below only hands out the new ids, in group order. A replaced backend's tracks are all new.
    std::vector<std::uint64_t>& known = known_ids_[g];
    known.assign(reports_[g]->size(), 0);
    if (solvers_[g]->replaced() != nullptr) return;
    const auto& ids = ids_[g];
    for (std::size_t k = 0; k < known.size(); ++k) {
      const std::uint64_t local = (*reports_[g])[k].id;
      const auto it = std::lower_bound(ids.begin(), ids.end(), std::make_pair(local, std::uint64_t{0}));
      if (it != ids.end() && it->first == local) known[k] = it->second;
    }
  };
  const auto match_start = Clock::now();
  if (pairs > 0 && pairs >= static_cast<std::size_t>(config_.parallel_min_pairs)) {
    // The slowest group of the last frame first (the pool hands tasks out in order): with more
    // groups than threads, the group that finishes last is then a short one, whose work items
    // the idle threads share. Which thread steps which group changes no result.
    task_order_.resize(active.size());
    for (std::size_t task = 0; task < active.size(); ++task) task_order_[task] = static_cast<int>(task);
    if (active.size() > static_cast<std::size_t>(executor_->threads())) {
      std::stable_sort(task_order_.begin(), task_order_.end(), [&](int a, int b) {
        return solvers_[static_cast<std::size_t>(active[static_cast<std::size_t>(a)])]->timings().total_us() >
               solvers_[static_cast<std::size_t>(active[static_cast<std::size_t>(b)])]->timings().total_us();
      });
    }
    executor_->run(static_cast<int>(active.size()),
                   [&](int task) { solve(task_order_[static_cast<std::size_t>(task)]); });
  } else {
    for (std::size_t task = 0; task < active.size(); ++task) solve(static_cast<int>(task));
  }
  result_.match_wall_us = microseconds(match_start, Clock::now());

  // Serial merge: translate local ids to global ones, handing out new ids in group order.
  for (int a : active) {
    const auto g = static_cast<std::size_t>(a);
    result_.timings += solvers_[g]->timings();
    if (const std::vector<TrackReport>* ended = solvers_[g]->replaced()) {
      retire(g, *ended);
      run_ends_.push_back(result_.tracks.size());
    }
    ids_scratch_.clear();
    const std::vector<TrackReport>& reports = *reports_[g];
    const std::vector<std::uint64_t>& known = known_ids_[g];  // global ids start at 1
    for (std::size_t k = 0; k < reports.size(); ++k) {
      TrackReport r = reports[k];
      const std::uint64_t global = known[k] != 0 ? known[k] : next_id_++;
      if (r.state != TrackState::Deleted) ids_scratch_.emplace_back(r.id, global);
      r.id = global;
      result_.tracks.push_back(r);
    }
    ids_[g].swap(ids_scratch_);
    run_ends_.push_back(result_.tracks.size());
  }
  sortById(result_.tracks, run_ends_, merged_, heads_);
}

}  // namespace cort
