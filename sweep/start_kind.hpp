// The kinds of start of a job (issue 13), one spelling each: the run loop
// works with the enum, the `attempt` table stores the text (unchanged:
// "planned", "guess", a guess variant's name, "polish", "imported").
#pragma once

#include <optional>
#include <string>
#include <string_view>

namespace cavopt {

enum class StartKind {
  kPlanned,  // round 1: warm from the planned seed, or cold where the plan starts cold
  kGuess,    // round 1: cold from the program's guess (also the fallback of a failed warm start)
  kVariant,  // round 1: cold from a variant of the guess (core/initial_guess.hpp)
  kPolish,   // rounds 2...: from a neighbour's solution, named exactly
  kImported, // round 1: from an imported solution of the same problem (attempt.seed_import)
};

/// A start: its kind and, for kVariant, the variant's name.
struct Start {
  StartKind kind = StartKind::kPlanned;
  std::string variant;
  friend bool operator==(const Start&, const Start&) = default;
};

/// The text stored in attempt.start.
std::string ToString(const Start& start);
/// The start a stored text names: nullopt for text that names no start of a
/// study's plan ("neighbour" of a single solve, an unknown variant).
std::optional<Start> StartFromString(std::string_view text);

}  // namespace cavopt
