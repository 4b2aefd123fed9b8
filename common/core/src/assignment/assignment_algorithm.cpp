#include "cort/assignment/assignment_algorithm.hpp"

#include <stdexcept>
#include <string>

#include "cort/assignment/hungarian.hpp"
#include "cort/assignment/jonker_volgenant.hpp"

namespace cort {

std::unique_ptr<AssignmentAlgorithm> makeAssignmentAlgorithm(AssignmentKind kind, double dummy_margin) {
  switch (kind) {
    case AssignmentKind::JonkerVolgenant:
      return std::make_unique<JonkerVolgenantAssignment>();
    case AssignmentKind::Hungarian:
      return std::make_unique<HungarianAssignment>(dummy_margin);
  }
  throw std::invalid_argument("unknown assignment algorithm kind " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace cort
