#include "core/kkt_linear_solver.hpp"

#include <HSLLoader.h>

#include <mutex>

#include "kkt/hsl_ma57_interface.hpp"

namespace cavopt {

void RegisterKktWithIpopt() {
  static std::once_flag once;
  std::call_once(once, [] {
    LSL_setMA57(&kkt::Ma57ad, &kkt::Ma57bd, &kkt::Ma57cd, &kkt::Ma57ed, &kkt::Ma57id);
  });
}

bool IpoptHasMa57() { return LSL_isMA57available() != 0; }

}  // namespace cavopt
