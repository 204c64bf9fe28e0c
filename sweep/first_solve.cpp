#include "sweep/first_solve.hpp"

namespace cavopt {

bool FirstSolve::PlannedEnded(bool seeded, std::optional<int> solution) {
  planned_done_ = true;
  planned_seeded_ = seeded;
  if (solution) planned_ok_ = solution;
  if (solution || !seeded || has_guess_) return false;
  has_guess_ = true;
  return true;
}

void FirstSolve::PlannedDropped() { planned_done_ = planned_seeded_ = true; }

void FirstSolve::GuessEnded(std::optional<int> solution) {
  guess_done_ = true;
  if (solution) guess_ok_ = solution;
}

void FirstSolve::EndedBefore(std::optional<int> solution) {
  ended_ = planned_done_ = guess_done_ = true;
  solution_ = solution;
}

bool FirstSolve::Settle() {
  if (ended_ || !planned_done_) return false;
  if (planned_ok_) {
    ended_ = true;
    solution_ = planned_ok_;
  } else if (!planned_seeded_) {
    ended_ = true;
  } else if (guess_done_) {
    ended_ = true;
    solution_ = guess_ok_;
  }
  return Solved();
}

}  // namespace cavopt
