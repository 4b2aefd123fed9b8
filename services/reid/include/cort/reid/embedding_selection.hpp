#pragma once
// Which detections of a frame get an embedding, under the configuration's per-class limits
// (`limits.max_per_class`): at most N of a class per frame, its N highest-scored. A crowd of
// one class then costs N crops, not one per person; the tracker matches the others on geometry
// alone (stage 1), as it does for any detection without an embedding.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "cort/tracker/class_names.hpp"
#include "cort/tracker/detection.hpp"

namespace cort::reid {

// Class name (matched case-insensitively against the frame's class table) -> the most
// embeddings of that class per frame. A class not named here is not limited.
using ClassEmbeddingLimits = std::map<std::string, std::size_t>;

// The indices of the detections to embed, ascending (so rows stay in the frame's order): every
// detection of an unlimited class, and of a limited class its `limit` highest scores, ties going
// to the earlier detection, so the choice is a function of the frame alone. A limit naming a
// class that `classes` does not have limits nothing. `skipped`, when given, is increased by the
// number of detections left out.
std::vector<std::size_t> selectForEmbedding(const std::vector<Detection>& detections, const ClassNames& classes,
                                            const ClassEmbeddingLimits& limits, std::size_t* skipped = nullptr);

}  // namespace cort::reid
