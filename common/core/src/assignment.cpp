#include "cort/assignment.hpp"

#include <stdexcept>
#include <string>

#include "cort/hungarian.hpp"
#include "cort/linear_assignment.hpp"

namespace cort {

std::unique_ptr<AssignmentSolver> makeAssignmentSolver(SolverKind kind, double dummy_margin) {
  switch (kind) {
    case SolverKind::JonkerVolgenant:
      return std::make_unique<JonkerVolgenantSolver>();
    case SolverKind::Hungarian:
      return std::make_unique<HungarianSolver>(dummy_margin);
  }
  throw std::invalid_argument("unknown assignment solver kind " +
                              std::to_string(static_cast<int>(kind)));
}

}  // namespace cort
