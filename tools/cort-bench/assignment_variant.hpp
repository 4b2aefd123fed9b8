#pragma once
// The dense-vs-sparse axis: how a benchmark configures the association. Set by key path through
// the core's key table (config_keys.hpp), so that cort-bench builds whether or not the core has
// exact sparse association (`assignment.sparse`, `stage2.motion_gate`): where a key is not in the
// table, the variants that need it are skipped with a message saying so, and the dense variant
// runs today's only path.

#include <string>

#include "cort/tracker/tracker_config.hpp"

namespace cort::bench {

enum class Association {
  Dense,        // assignment.sparse: false (or, without that key, the only path there is)
  Sparse,       // assignment.sparse: true, stage2.motion_gate: 0 (exact: the dense path's result)
  SparseGated,  // assignment.sparse: true, stage2.motion_gate: the gate given on the command line
};

const char* toString(Association association);  // "dense", "sparse", "sparse-gated"

// Sets `association`'s keys on `config`. Returns "" when done, else why the variant cannot run
// in this build (a key missing from the table, a value the key or validate() refuses), for
// state.SkipWithError.
std::string applyAssociation(TrackerConfig& config, Association association, double motion_gate);

}  // namespace cort::bench
