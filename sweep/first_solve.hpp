// A job's first solve (issue 13): its planned start, then, if that was warm
// and failed, the cold "guess" start. The first solve's solution seeds the
// job's dependants, whatever its other starts find. One set of transitions
// for a live run (as starts end) and a resumed one (from the attempt rows).
//
//   FirstSolve f;
//   if (f.PlannedEnded(/*seeded=*/true, std::nullopt)) QueueGuess();  // warm, failed
//   f.GuessEnded(7);                 // attempt 7 converged
//   if (f.Settle()) OnSolved(*f.Solution());
#pragma once

#include <optional>

namespace cavopt {

class FirstSolve {
 public:
  /// A cold "guess" start runs besides the planned one (an extra start of
  /// the study, or the fallback of a failed warm planned start).
  void ExpectGuess() { has_guess_ = true; }
  bool ExpectsGuess() const { return has_guess_; }

  /// The planned start ended, warm (`seeded`) or cold; `solution` is its
  /// attempt if it converged. True when the cold guess start must follow it
  /// (warm, failed, and no guess start expected yet); it is then expected.
  bool PlannedEnded(bool seeded, std::optional<int> solution);
  /// The planned start need not run: its seed failed, and the guess start
  /// the job has anyway is its first solve.
  void PlannedDropped();
  void GuessEnded(std::optional<int> solution);
  /// Ended before this run (by another study's run, or an older cavopt):
  /// `solution` is the stored solution's version, if there is one.
  void EndedBefore(std::optional<int> solution);

  /// Decides whether the first solve has ended: the planned start converged,
  /// or failed cold, or failed warm and the guess start ended. True once:
  /// on the call at which it ends with a solution.
  bool Settle();

  bool Ended() const { return ended_; }  // with a solution or without
  bool Solved() const { return ended_ && solution_.has_value(); }
  /// The attempt whose solution the first solve found.
  std::optional<int> Solution() const { return solution_; }
  /// Its solution came from the warm planned start (else: a cold one).
  bool Warm() const { return solution_ == planned_ok_ && planned_seeded_; }

 private:
  bool ended_ = false;
  std::optional<int> solution_;
  bool planned_done_ = false, planned_seeded_ = false;
  std::optional<int> planned_ok_;
  bool has_guess_ = false, guess_done_ = false;
  std::optional<int> guess_ok_;
};

}  // namespace cavopt
