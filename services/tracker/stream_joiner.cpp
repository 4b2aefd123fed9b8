#include "stream_joiner.hpp"

#include <algorithm>
#include <climits>

namespace cort::service {

StreamJoiner::StreamJoiner(bool expect_embeddings, std::chrono::microseconds max_wait, std::size_t max_pending)
    : expect_embeddings_(expect_embeddings), max_wait_(max_wait), max_pending_(std::max<std::size_t>(1, max_pending)) {}

void StreamJoiner::addDetections(const std::string& stream, Frame frame, Clock::time_point now) {
  StreamState& s = streams_[stream];
  Pending p{std::move(frame), now + max_wait_, false};
  joinEarly(s, p, now);
  s.frames.push_back(std::move(p));
}

void StreamJoiner::joinEarly(StreamState& s, Pending& p, Clock::time_point now) {
  const auto early = s.early.find(p.frame.number);
  if (early == s.early.end()) return;
  const bool adopted = s.adopted.erase(p.frame.number) > 0;
  // Counted stale when it came, before the restart showed it belonged to the new run.
  if (join(s, p, std::move(early->second), now) && adopted) --stats_.stale_embeddings;
  s.early.erase(early);
}

bool StreamJoiner::join(StreamState& s, Pending& p, EmbeddingMatrix embeddings, Clock::time_point now) {
  if (embeddings.cols() == 0) {
    // None for this frame: nothing to wait for (release sees it joined without embeddings). A
    // frame without detections needs none.
    p.has_embeddings = p.frame.detections.empty();
  } else if (static_cast<std::size_t>(embeddings.rows()) != p.frame.detections.size()) {
    ++stats_.mismatched_embeddings;
    return false;
  } else {
    p.frame.embeddings = std::move(embeddings);
    p.has_embeddings = true;
  }
  s.newest_joined = std::max(s.newest_joined, p.frame.number);
  s.joined_at = now;
  return true;
}

void StreamJoiner::addEmbeddings(const std::string& stream, std::int64_t frame, EmbeddingMatrix embeddings,
                                 Clock::time_point now) {
  StreamState& s = streams_[stream];
  if (frame <= s.last_released) {
    ++stats_.stale_embeddings;
    s.behind.emplace_back(frame, std::move(embeddings));
    while (s.behind.size() > kMaxBehind) s.behind.pop_front();
    return;
  }
  for (Pending& p : s.frames) {
    if (p.frame.number != frame) continue;
    join(s, p, std::move(embeddings), now);
    return;
  }
  // Before its frame: keep it, boundedly (the oldest goes first).
  s.adopted.erase(frame);  // a kept one of the same frame is replaced (it was counted stale)
  s.early[frame] = std::move(embeddings);
  while (s.early.size() > max_pending_) {
    s.adopted.erase(s.early.begin()->first);
    s.early.erase(s.early.begin());
  }
}

std::vector<JoinedFrame> StreamJoiner::release(Clock::time_point now) {
  std::vector<JoinedFrame> out;
  for (auto& [name, s] : streams_) {
    // Frames leave in arrival order: a later frame never overtakes an earlier one that waits.
    while (!s.frames.empty()) {
      Pending& p = s.frames.front();
      const bool ready = !expect_embeddings_ || p.has_embeddings;
      // Joined without embeddings (none), or a later frame was joined first.
      const bool skipped = s.newest_joined >= p.frame.number;
      const bool timed_out = now >= p.deadline;
      const bool overflow = s.frames.size() > max_pending_;
      if (!ready && !skipped && !timed_out && !overflow) break;
      JoinedFrame j{name, std::move(p.frame), expect_embeddings_ && !p.has_embeddings};
      if (j.iou_only) {
        j.frame.embeddings.resize(0, 0);
        ++(skipped ? stats_.skipped : timed_out ? stats_.late : stats_.overflow);
      } else if (expect_embeddings_) {
        ++stats_.joined;
      }
      s.last_released = std::max(s.last_released, j.frame.number);
      s.frames.pop_front();
      out.push_back(std::move(j));
    }
    // Early embeddings for frames already released can never be used.
    while (!s.early.empty() && s.early.begin()->first <= s.last_released) {
      s.adopted.erase(s.early.begin()->first);
      s.early.erase(s.early.begin());
      ++stats_.stale_embeddings;
    }
  }
  return out;
}

std::vector<JoinedFrame> StreamJoiner::endStream(const std::string& stream, bool restarting, std::int64_t keep_from) {
  std::vector<JoinedFrame> out;
  const auto it = streams_.find(stream);
  if (it == streams_.end()) return out;
  StreamState& s = it->second;
  for (Pending& p : s.frames) {
    JoinedFrame j{stream, std::move(p.frame), expect_embeddings_ && !p.has_embeddings};
    if (j.iou_only) {
      j.frame.embeddings.resize(0, 0);
      ++stats_.run_end;
    } else if (expect_embeddings_) {
      ++stats_.joined;
    }
    out.push_back(std::move(j));
  }
  // Embeddings still waiting for their frame never get it (this run is over), unless the next
  // run's frames are numbered on from keep_from.
  StreamState next;
  for (auto& [frame, embeddings] : s.early) {
    if (restarting && frame >= keep_from && s.adopted.count(frame) == 0) {
      next.early[frame] = std::move(embeddings);
    } else if (s.adopted.count(frame) == 0) {
      ++stats_.stale_embeddings;
    }
  }
  if (restarting) {
    for (auto& [frame, embeddings] : s.behind) {  // arrival order: the last of a frame wins
      if (next.early.count(frame) != 0 && next.adopted.count(frame) == 0) continue;  // kept above, newer
      next.early[frame] = std::move(embeddings);
      next.adopted.insert(frame);
    }
  }
  if (!next.early.empty()) {
    next.joined_at = s.joined_at;
    s = std::move(next);
  } else {
    streams_.erase(it);
  }
  return out;
}

bool StreamJoiner::full(Clock::time_point now) const {
  if (!expect_embeddings_) return false;  // frames leave at the next release, whatever comes
  return std::any_of(streams_.begin(), streams_.end(), [&](const auto& named) {
    const StreamState& s = named.second;
    return s.frames.size() >= max_pending_ && now < std::max(s.joined_at + max_wait_, s.frames.front().deadline);
  });
}

StreamJoiner::Clock::time_point StreamJoiner::nextDeadline() const {
  auto next = Clock::time_point::max();
  for (const auto& [name, s] : streams_) {
    if (!s.frames.empty()) next = std::min(next, s.frames.front().deadline);
  }
  return next;
}

}  // namespace cort::service
