#pragma once
// The dense-vs-sparse axis: how a benchmark configures the association
// (`assignment.sparse`, `stage2.motion_gate`; deploy/config/README.md).

#include <string>

#include "cort/tracker/tracker_config.hpp"

namespace cort::bench {

enum class Association {
  Dense,        // assignment.sparse: false
  Sparse,       // assignment.sparse: true, stage2.motion_gate: 0 (exact: the dense path's result)
  SparseGated,  // assignment.sparse: true, stage2.motion_gate: the gate given on the command line
};

const char* toString(Association association);  // "dense", "sparse", "sparse-gated"

// Sets `association`'s keys on `config`. Returns "" when done, else why validate() refuses the
// result (e.g. a motion gate out of range), for state.SkipWithError.
std::string applyAssociation(TrackerConfig& config, Association association, double motion_gate);

}  // namespace cort::bench
