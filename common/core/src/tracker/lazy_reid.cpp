#include "cort/tracker/lazy_reid.hpp"

namespace cort {

bool isRefreshFrame(std::int64_t number, int refresh_period) {
  return refresh_period > 0 && number % refresh_period == 0;
}

EmbeddingNeed embeddingNeed(std::int64_t number, int refresh_period) {
  return isRefreshFrame(number, refresh_period) ? EmbeddingNeed::All : EmbeddingNeed::Unmatched;
}

void keepOnlyEmbeddings(Frame& frame, const std::vector<int>& rows) {
  if (!frame.hasEmbeddings()) return;
  frame.embedded.assign(frame.detections.size(), 0);
  for (int r : rows) frame.embedded[static_cast<std::size_t>(r)] = 1;
}

const FrameResult& stepLazily(Tracker& tracker, Frame& frame, int refresh_period, std::size_t* used) {
  const std::vector<int>& rows = tracker.prepare(frame, embeddingNeed(frame.number, refresh_period));
  keepOnlyEmbeddings(frame, rows);
  if (used != nullptr) *used = frame.hasEmbeddings() ? rows.size() : 0;
  return tracker.step(frame);
}

}  // namespace cort
