#pragma once
// Lazy re-ID, as in the paper: per frame only the detections stage 1 leaves unmatched get an
// embedding (Tracker::prepare says which), and every `refresh_period` frames all of them do, so
// that tracks matched on geometry alone keep refreshing their appearance history.
//
// The same rule runs offline (cort-track with an embeddings file that holds every row) and over
// DDS (cort-tracker asking cort-reid), so both give the same tracks for the same embeddings.

#include <cstdint>
#include <vector>

#include "cort/tracker/tracker.hpp"

namespace cort {

// Whether frame `number` asks for every detection's embedding: refresh_period > 0 and number a
// multiple of it (frame numbers, not a count of frames seen, so that a replayed or restarted
// stream refreshes on the same frames). 0 never refreshes.
bool isRefreshFrame(std::int64_t number, int refresh_period);

// What prepare() should ask for on frame `number`.
EmbeddingNeed embeddingNeed(std::int64_t number, int refresh_period);

// Marks only `rows` (ascending frame-level indices) of frame.embeddings as present, the rest
// absent (frame.embedded), as if a re-ID service had computed only those. A frame without
// embeddings is left as it is.
void keepOnlyEmbeddings(Frame& frame, const std::vector<int>& rows);

// One lazy step with every embedding at hand (offline): prepare, keep only the rows asked for,
// step. `frame` ends with its mask set. `used` (if not null) gets the number of rows used.
const FrameResult& stepLazily(Tracker& tracker, Frame& frame, int refresh_period, std::size_t* used = nullptr);

}  // namespace cort
