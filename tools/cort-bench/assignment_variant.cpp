#include "assignment_variant.hpp"

#include <exception>

namespace cort::bench {

const char* toString(Association association) {
  switch (association) {
    case Association::Dense: return "dense";
    case Association::Sparse: return "sparse";
    case Association::SparseGated: return "sparse-gated";
  }
  return "?";
}

std::string applyAssociation(TrackerConfig& config, Association association, double motion_gate) {
  config.assignment.sparse = association != Association::Dense;
  config.stage2.motion_gate = association == Association::SparseGated ? motion_gate : 0.0;
  try {
    validate(config);
  } catch (const std::exception& e) {
    return std::string(toString(association)) + ": " + e.what();
  }
  return "";
}

}  // namespace cort::bench
