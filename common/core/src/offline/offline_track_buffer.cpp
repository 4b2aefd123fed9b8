#include "cort/offline/offline_track_buffer.hpp"

#include <algorithm>
#include <map>

namespace cort {

namespace {

bool matched(const TrackReport& r) { return r.state == TrackState::Effective && r.misses == 0; }

Box lerp(const Box& a, const Box& b, double w) {
  return {a.x1 + w * (b.x1 - a.x1), a.y1 + w * (b.y1 - a.y1), a.x2 + w * (b.x2 - a.x2), a.y2 + w * (b.y2 - a.y2)};
}

}  // namespace

OfflineTrackBuffer::OfflineTrackBuffer(const OfflineParams& offline, const OutputParams& output)
    : offline_(offline), output_(output) {}

void OfflineTrackBuffer::add(const FrameResult& frame) {
  frames_.push_back(frame.frame);
  reports_.push_back(frame.tracks);
}

std::vector<std::pair<std::int64_t, std::vector<TrackReport>>> OfflineTrackBuffer::finish() const {
  // Each track's life as (frame position, report), in frame order.
  std::map<std::uint64_t, std::vector<std::pair<std::size_t, const TrackReport*>>> lives;
  for (std::size_t f = 0; f < reports_.size(); ++f) {
    for (const TrackReport& r : reports_[f]) lives[r.id].emplace_back(f, &r);
  }

  std::vector<std::pair<std::int64_t, std::vector<TrackReport>>> out(frames_.size());
  for (std::size_t f = 0; f < frames_.size(); ++f) out[f].first = frames_[f];

  for (const auto& [id, life] : lives) {
    const bool confirmed = std::any_of(life.begin(), life.end(), [](const auto& e) {
      return e.second->state == TrackState::Effective;
    });
    std::uint32_t hits = 0;
    for (const auto& e : life) hits = std::max(hits, e.second->hits);
    if (hits < static_cast<std::uint32_t>(offline_.min_track_hits)) continue;
    std::size_t last_match = life.size();  // index in `life` of the previous matched report
    for (std::size_t i = 0; i < life.size(); ++i) {
      const auto [f, r] = life[i];
      if (r->state == TrackState::Deleted) continue;
      if (r->state == TrackState::Tentative) {
        if (output_.tentative || (offline_.backfill_tentative && confirmed)) out[f].second.push_back(*r);
        continue;
      }
      if (matched(*r)) {
        // Close the gap since the previous match, if it is short enough to interpolate.
        if (offline_.max_interpolation_gap > 0 && last_match < life.size() && i - last_match > 1 &&
            static_cast<int>(i - last_match - 1) <= offline_.max_interpolation_gap) {
          const TrackReport& a = *life[last_match].second;
          const double span = static_cast<double>(i - last_match);
          for (std::size_t k = last_match + 1; k < i; ++k) {
            TrackReport filled = *life[k].second;
            filled.box = lerp(a.box, r->box, static_cast<double>(k - last_match) / span);
            auto& rows = out[life[k].first].second;
            // Replace a dead-reckoned row already written for this frame, or add one.
            // A copy of `id`: C++17 lambdas cannot capture a structured binding (clang rejects it).
            const auto it = std::find_if(rows.begin(), rows.end(),
                                         [track_id = id](const TrackReport& t) { return t.id == track_id; });
            if (it != rows.end()) {
              *it = filled;
            } else {
              rows.push_back(filled);
            }
          }
        }
        out[f].second.push_back(*r);
        last_match = i;
      } else if (output_.dead_reckoned) {
        out[f].second.push_back(*r);
      }
    }
  }
  for (auto& [frame, rows] : out) {
    std::sort(rows.begin(), rows.end(), [](const TrackReport& a, const TrackReport& b) { return a.id < b.id; });
  }
  return out;
}

}  // namespace cort
