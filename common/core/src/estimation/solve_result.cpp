#include "ilm/core/estimation/solve_result.hpp"

namespace ilm {

std::string_view to_string(SolveStatus status) {
  switch (status) {
    case SolveStatus::Ok:
      return "ok";
    case SolveStatus::TooFewLandmarks:
      return "too_few_landmarks";
    case SolveStatus::InvalidInput:
      return "invalid_input";
    case SolveStatus::TooManyLandmarks:
      return "too_many_landmarks";
    case SolveStatus::DegenerateGeometry:
      return "degenerate_geometry";
    case SolveStatus::HighError:
      return "high_error";
    case SolveStatus::Ambiguous:
      return "ambiguous";
    case SolveStatus::NotLocalized:
      return "not_localized";
  }
  return "unknown";
}

}  // namespace ilm
