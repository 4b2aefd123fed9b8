#include "cort/offline/fixed_lag_refiner.hpp"

#include <utility>

namespace cort {

FixedLagRefiner::FixedLagRefiner(const OfflineParams& offline, const OutputParams& output, std::size_t lag)
    : buffer_(offline, output), lag_(lag) {}

void FixedLagRefiner::collect(std::vector<FrameRows> decided) {
  for (FrameRows& f : decided) {
    // A frame already returned (refined on a copy when it was due) is not returned again.
    if (decided_++ >= emitted_) ready_.push_back(std::move(f));
  }
}

std::vector<FixedLagRefiner::FrameRows> FixedLagRefiner::add(const FrameResult& frame) {
  buffer_.add(frame);
  ++added_;
  collect(buffer_.take());
  std::vector<FrameRows> out;
  if (added_ <= lag_) return out;
  // The frame due now: position added_ - 1 - lag_ (= emitted_: one comes out per add).
  if (!ready_.empty()) {
    out.push_back(std::move(ready_.front()));
    ready_.pop_front();
  } else {
    // Not decided yet: refine it with what is known now, on a copy. The copy's frames start at
    // the buffer's first held one, position decided_ (<= emitted_).
    OfflineTrackBuffer ended = buffer_;
    std::vector<FrameRows> rest = ended.finishKeepingUndecided();
    out.push_back(std::move(rest[emitted_ - decided_]));
  }
  ++emitted_;
  return out;
}

std::vector<FixedLagRefiner::FrameRows> FixedLagRefiner::finish() {
  collect(buffer_.finish());
  std::vector<FrameRows> out(std::make_move_iterator(ready_.begin()), std::make_move_iterator(ready_.end()));
  ready_.clear();
  emitted_ = added_;
  return out;
}

}  // namespace cort
