#include "cort/offline/offline_track_buffer.hpp"

#include <algorithm>
#include <limits>

namespace cort {

namespace {

constexpr std::size_t kNowhere = std::numeric_limits<std::size_t>::max();

bool matched(const TrackReport& r) { return r.state == TrackState::Effective && r.misses == 0; }

Box lerp(const Box& a, const Box& b, double w) {
  return {a.x1 + w * (b.x1 - a.x1), a.y1 + w * (b.y1 - a.y1), a.x2 + w * (b.x2 - a.x2), a.y2 + w * (b.y2 - a.y2)};
}

}  // namespace

OfflineTrackBuffer::OfflineTrackBuffer(const OfflineParams& offline, const OutputParams& output)
    : offline_(offline), output_(output) {}

std::vector<TrackReport>& OfflineTrackBuffer::rowsAt(std::size_t position) {
  return frames_[position - base_].second;
}

void OfflineTrackBuffer::write(std::uint64_t id, Life& life, std::size_t position, const TrackReport& row) {
  auto& rows = rowsAt(position);
  // Replace a dead-reckoned row already written for this frame (interpolation), or add one.
  const auto it = std::find_if(rows.begin(), rows.end(), [id](const TrackReport& t) { return t.id == id; });
  if (it != rows.end()) {
    *it = row;
  } else {
    rows.push_back(row);
  }
  if (!life.wrote_row) {
    life.wrote_row = true;
    ++reported_tracks_;
  }
}

// One report of a kept track, in life order: what refining the whole life at once does with it.
void OfflineTrackBuffer::processEntry(std::uint64_t id, Life& life, const Entry& entry) {
  const TrackReport& r = entry.report;
  const std::size_t i = life.index++;
  const int gap = offline_.max_interpolation_gap;
  if (matched(r)) {
    // Close the gap since the previous match, if it is short enough to interpolate: since_match
    // then holds exactly the reports in between.
    if (gap > 0 && life.has_match && i - life.last_match > 1 && static_cast<int>(i - life.last_match - 1) <= gap) {
      const double span = static_cast<double>(i - life.last_match);
      for (std::size_t j = 0; j < life.since_match.size(); ++j) {
        const Entry& between = life.since_match[j];  // life index last_match + 1 + j
        TrackReport filled = between.report;
        filled.box = lerp(life.last_match_box, r.box, static_cast<double>(j + 1) / span);
        write(id, life, between.position, filled);
      }
    }
    write(id, life, entry.position, r);
    life.has_match = true;
    life.last_match = i;
    life.last_match_box = r.box;
    life.since_match.clear();
    return;
  }
  if (r.state == TrackState::Tentative) {
    if (output_.tentative || (offline_.backfill_tentative && life.confirmed)) write(id, life, entry.position, r);
  } else if (r.state != TrackState::Deleted && output_.dead_reckoned) {
    write(id, life, entry.position, r);
  }
  // Every report after a match (whatever its state) is filled when the next match comes within
  // the gap; once more than `gap` reports came, none can be.
  if (gap > 0 && life.has_match) {
    if (i - life.last_match <= static_cast<std::size_t>(gap)) {
      life.since_match.push_back(entry);
    } else {
      life.since_match.clear();
    }
  }
}

void OfflineTrackBuffer::process(std::uint64_t id, Life& life, bool ended) {
  if (!life.kept) {
    if (!ended) return;
    life.waiting.clear();  // too few hits over its whole life: dropped
    return;
  }
  // Tentative reports wait for the track's confirmation when only that decides whether they are
  // written (backfill); confirmation is final once seen, and an ended track is never confirmed.
  const bool tentative_waits = !output_.tentative && offline_.backfill_tentative && !life.confirmed && !ended;
  while (!life.waiting.empty()) {
    if (tentative_waits && life.waiting.front().report.state == TrackState::Tentative) return;
    processEntry(id, life, life.waiting.front());
    life.waiting.pop_front();
  }
  if (ended) life.since_match.clear();
}

std::size_t OfflineTrackBuffer::heldFrom(const Life& life) const {
  if (!life.waiting.empty()) return life.waiting.front().position;
  if (!life.since_match.empty()) return life.since_match.front().position;
  return kNowhere;
}

void OfflineTrackBuffer::add(const FrameResult& frame) {
  const std::size_t position = next_position_++;
  frames_.emplace_back(frame.frame, std::vector<TrackReport>());
  for (const TrackReport& r : frame.tracks) {
    Life& life = lives_[r.id];
    life.last_seen = position;
    life.confirmed = life.confirmed || r.state == TrackState::Effective;
    life.hits = std::max(life.hits, r.hits);
    life.kept = life.hits >= static_cast<std::uint32_t>(std::max(0, offline_.min_track_hits));
    life.waiting.push_back({position, r});
    process(r.id, life, /*ended=*/false);
  }
  // A track missing from this frame has ended (see the header).
  for (auto it = lives_.begin(); it != lives_.end();) {
    if (it->second.last_seen == position) {
      ++it;
      continue;
    }
    process(it->first, it->second, /*ended=*/true);
    it = lives_.erase(it);
  }
  max_held_frames_ = std::max(max_held_frames_, frames_.size());
}

std::vector<OfflineTrackBuffer::FrameRows> OfflineTrackBuffer::take() {
  std::size_t held_from = next_position_;
  for (const auto& [id, life] : lives_) held_from = std::min(held_from, heldFrom(life));
  std::vector<FrameRows> out;
  while (base_ < held_from && !frames_.empty()) {
    out.push_back(std::move(frames_.front()));
    frames_.pop_front();
    ++base_;
    auto& rows = out.back().second;
    std::sort(rows.begin(), rows.end(), [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
  }
  return out;
}

void OfflineTrackBuffer::writeAsOnline(std::uint64_t id, Life& life) {
  for (const Entry& e : life.waiting)
    if (isReported(e.report, output_)) write(id, life, e.position, e.report);
  life.waiting.clear();
}

std::vector<OfflineTrackBuffer::FrameRows> OfflineTrackBuffer::finishKeepingUndecided() {
  for (auto& [id, life] : lives_) {
    if (life.kept) {
      process(id, life, /*ended=*/true);
    } else {
      writeAsOnline(id, life);
    }
  }
  lives_.clear();
  return take();
}

std::vector<OfflineTrackBuffer::FrameRows> OfflineTrackBuffer::finish() {
  for (auto& [id, life] : lives_) process(id, life, /*ended=*/true);
  lives_.clear();
  return take();
}

}  // namespace cort
