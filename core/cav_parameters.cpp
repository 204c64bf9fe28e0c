#include "core/cav_parameters.hpp"

#include <cmath>
#include <sstream>

namespace cavopt {

void CavParameters::SetLdMax(double ld_max) {
  const double cl_star = model.ClStar();  // held fixed, spec §10
  model.cd0 = cl_star / (2.0 * ld_max);
  model.k_polar = 1.0 / (2.0 * cl_star * ld_max);
}

double CavParameters::EntryDynamicPressure() const {
  const double h0 = r0.norm() - model.re;
  return 0.5 * model.rho0 * std::exp(-h0 / model.scale_height) * v0.squaredNorm();
}

namespace {
bool Fail(std::string* why, const std::string& field, const std::string& what) {
  if (why) *why = field + ": " + what;
  return false;
}
bool Positive(double v, const char* field, std::string* why) {
  if (std::isfinite(v) && v > 0.0) return true;
  std::ostringstream s;
  s << "must be finite and > 0 (is " << v << ")";
  return Fail(why, field, s.str());
}
}  // namespace

bool CavParameters::IsValid(std::string* why) const {
  const ModelConstants& m = model;
  if (!Positive(m.mass, "mass", why) || !Positive(m.area, "area", why) ||
      !Positive(m.cd0, "cd0", why) || !Positive(m.k_polar, "k_polar", why) ||
      !Positive(m.cl_alpha, "cl_alpha", why) || !Positive(m.rho0, "rho0", why) ||
      !Positive(m.scale_height, "scale_height", why) ||
      !Positive(m.re, "re", why) || !Positive(m.mu, "mu", why) ||
      !Positive(m.kq, "kq", why) || !Positive(m.g0, "g0", why) ||
      !Positive(speed_f, "speed_f", why) ||
      !Positive(alpha_max, "alpha_max", why) ||
      !Positive(u_alpha_max, "u_alpha_max", why) ||
      !Positive(u_sigma_max, "u_sigma_max", why) ||
      !Positive(accel_max_g, "accel_max_g", why) ||
      !Positive(sigma_bound, "sigma_bound", why))
    return false;
  if (!std::isfinite(m.omega)) return Fail(why, "omega", "must be finite");
  if (!(q_min >= 0.0) || !std::isfinite(q_min))
    return Fail(why, "q_min", "must be finite and >= 0");
  const double q0 = EntryDynamicPressure();
  if (q_min >= q0 && !relax_initial_path) {
    std::ostringstream s;
    s << "must be below the entry dynamic pressure " << q0 << " Pa (is " << q_min << ")";
    return Fail(why, "q_min", s.str());
  }
  if (heat_load_max && !(*heat_load_max > 0.0))
    return Fail(why, "heat_load_max", "must be > 0 when set");
  if (k1 < 0.0 || !std::isfinite(k1)) return Fail(why, "k1", "must be finite and >= 0");
  if (k2 < 0.0 || !std::isfinite(k2)) return Fail(why, "k2", "must be finite and >= 0");
  if (k3 < 0.0 || !std::isfinite(k3)) return Fail(why, "k3", "must be finite and >= 0");
  if (k1 + k2 + k3 <= 0.0) return Fail(why, "k1+k2+k3", "at least one weight must be > 0");
  if (!(alpha_min <= alpha_f && alpha_f <= alpha_max))
    return Fail(why, "alpha_f", "must lie in [alpha_min, alpha_max]");
  if (!(tf_min >= 0.0 && tf_max > tf_min))
    return Fail(why, "tf_max", "must exceed tf_min >= 0");
  if (!(rf.norm() >= m.re)) return Fail(why, "rf", "target must lie on or above Re");
  if (!(r0.norm() > m.re)) return Fail(why, "r0", "entry must lie above Re");
  if (!(speed_f_window >= 0.0 && speed_f_window < speed_f))
    return Fail(why, "speed_f_window", "must lie in [0, speed_f)");
  if (!(gamma_f_window >= 0.0 && gamma_f_window < M_PI / 2))
    return Fail(why, "gamma_f_window", "must lie in [0, 90) deg");
  if (alpha0 && !(*alpha0 >= alpha_min && *alpha0 <= alpha_max))
    return Fail(why, "alpha0", "must lie in [alpha_min, alpha_max]");
  if (sigma0 && !(std::abs(*sigma0) <= sigma_bound))
    return Fail(why, "sigma0", "must lie in [-sigma_bound, sigma_bound]");
  if (!(target_miss_weight >= 0.0) || !std::isfinite(target_miss_weight))
    return Fail(why, "target_miss_weight", "must be finite and >= 0");
  if (!(heat_load_weight >= 0.0) || !std::isfinite(heat_load_weight))
    return Fail(why, "heat_load_weight", "must be finite and >= 0");
  if (!(gamma_f > -M_PI / 2 && gamma_f < M_PI / 2))
    return Fail(why, "gamma_f", "must lie strictly inside (-90, 90) deg");
  return true;
}

}  // namespace cavopt
