#include "assignment_variant.hpp"

#include <exception>

#include "cort/tracker/config_keys.hpp"

namespace cort::bench {
namespace {

constexpr const char* kSparseKey = "assignment.sparse";
constexpr const char* kGateKey = "stage2.motion_gate";

// "" when set; else the reason. `required`: a missing key is a reason (else it is ignored).
std::string setKey(TrackerConfig& config, const char* path, const ConfigValue& value, bool required) {
  const ConfigKey* key = findConfigKey(path);
  if (key == nullptr || !key->hasField()) {
    if (!required) return "";
    return std::string(path) + " is not in this build's configuration key table (no exact sparse association " +
           "in the core yet): variant skipped";
  }
  try {
    key->set(config, value);
  } catch (const std::exception& e) {
    return std::string(path) + ": " + e.what();
  }
  return "";
}

}  // namespace

const char* toString(Association association) {
  switch (association) {
    case Association::Dense: return "dense";
    case Association::Sparse: return "sparse";
    case Association::SparseGated: return "sparse-gated";
  }
  return "?";
}

std::string applyAssociation(TrackerConfig& config, Association association, double motion_gate) {
  std::string why;
  switch (association) {
    case Association::Dense:
      // Without the key the core has only the dense path, which is this variant.
      why = setKey(config, kSparseKey, false, false);
      break;
    case Association::Sparse:
      why = setKey(config, kSparseKey, true, true);
      if (why.empty()) why = setKey(config, kGateKey, 0.0, false);
      break;
    case Association::SparseGated:
      why = setKey(config, kSparseKey, true, true);
      if (why.empty()) why = setKey(config, kGateKey, motion_gate, true);
      break;
  }
  if (!why.empty()) return why;
  try {
    validate(config);
  } catch (const std::exception& e) {
    return std::string(toString(association)) + ": " + e.what();
  }
  return "";
}

}  // namespace cort::bench
