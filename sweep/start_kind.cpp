#include "sweep/start_kind.hpp"

#include <algorithm>

#include "core/initial_guess.hpp"

namespace cavopt {

namespace {
constexpr std::string_view kPlannedText = "planned", kGuessText = "guess", kPolishText = "polish",
                           kImportedText = "imported";
}  // namespace

std::string ToString(const Start& start) {
  switch (start.kind) {
    case StartKind::kPlanned: return std::string(kPlannedText);
    case StartKind::kGuess: return std::string(kGuessText);
    case StartKind::kVariant: return start.variant;
    case StartKind::kPolish: return std::string(kPolishText);
    case StartKind::kImported: return std::string(kImportedText);
  }
  return {};
}

std::optional<Start> StartFromString(std::string_view text) {
  if (text == kPlannedText) return Start{StartKind::kPlanned, {}};
  if (text == kGuessText) return Start{StartKind::kGuess, {}};
  if (text == kPolishText) return Start{StartKind::kPolish, {}};
  if (text == kImportedText) return Start{StartKind::kImported, {}};
  const std::vector<std::string>& variants = GuessVariantNames();
  if (std::find(variants.begin(), variants.end(), text) != variants.end())
    return Start{StartKind::kVariant, std::string(text)};
  return std::nullopt;
}

}  // namespace cavopt
