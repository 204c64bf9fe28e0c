#include "core/transcription.hpp"

namespace cavopt {

const char* ToString(CollocationScheme s) {
  switch (s) {
    case CollocationScheme::kLgl: return "lgl";
    case CollocationScheme::kTrapezoidal: return "trapezoidal";
  }
  return "?";
}

}  // namespace cavopt
