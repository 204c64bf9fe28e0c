#include "core/cav_transcription.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <stdexcept>

#include "core/costate_estimate.hpp"
#include "core/jet.hpp"

namespace cavopt {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Which node variables each defect row's f_i depends on, besides x_i itself
// (whose D_kk entry shares the slot): the sparsity of Eq. 2.21.
std::vector<int> DefectDeps(int i) {
  if (i < 3) return {i, 3 + i};                     // r' = v
  if (i < 6) return {0, 1, 2, 3, 4, 5, 6, 7};       // v' = a(r, v, alpha, sigma)
  if (i == kAlpha) return {kAlpha, kStateDim + kUAlpha};
  return {kSigma, kStateDim + kUSigma};
}

std::vector<int> PathDeps(int p) {
  switch (p) {
    case kPathRadius: return {0, 1, 2};
    case kPathSpeed: return {3, 4, 5};
    case kPathQ: return {0, 1, 2, 3, 4, 5};
    default: return {0, 1, 2, 3, 4, 5, 6};  // accel: r, v, alpha
  }
}

template <class T>
std::array<T, kNodeDim> Seed(const std::array<double, kNodeDim>& z) {
  std::array<T, kNodeDim> s;
  for (int j = 0; j < kNodeDim; ++j) s[j] = T::Variable(z[j], j);
  return s;
}

}  // namespace

CavTranscription::CavTranscription(const CavParameters& params, int degree)
    : CavTranscription(params, degree >= 2 ? Mesh::Single(degree)
                                           : throw std::invalid_argument(
                                                 "CavTranscription: degree N must be >= 2")) {}

CavTranscription::CavTranscription(const CavParameters& params, const Mesh& mesh)
    : params_(params), units_(params.model), mesh_(mesh), num_nodes_(mesh.NumNodes()),
      num_zero_modes_(mesh.zero_mode() ? kStateDim * mesh.NumSegments() : 0) {
  if (num_nodes_ < 3) throw std::invalid_argument("CavTranscription: a mesh needs >= 3 nodes");
  std::string why;
  if (!params.IsValid(&why)) throw std::invalid_argument("CavTranscription: " + why);
  ctx_ = MakeNodeContext(NodeContextInputsOf(params));
  for (int j = 0; j < 3; ++j) to_canonical_[j] = 1.0 / units_.length;
  for (int j = 3; j < 6; ++j) to_canonical_[j] = 1.0 / units_.velocity;
  to_canonical_[kAlpha] = to_canonical_[kSigma] = 1.0;
  to_canonical_[kStateDim + kUAlpha] = to_canonical_[kStateDim + kUSigma] = units_.time;
  for (int s = 0; s < mesh_.NumSegments(); ++s) grids_.push_back(MakeLglGrid(mesh_.Degree(s)));
  node_weight_ = NodeWeights(mesh_, grids_);
  node_tau_ = NodeTaus(mesh_);
  BuildRows();
  BuildPatterns();
}

void CavTranscription::BuildRows() {
  int row = 0;
  path_base_.assign(num_nodes_, -1);
  defect_base_.resize(mesh_.NumSegments());
  for (int s = 0; s < mesh_.NumSegments(); ++s) {
    defect_base_[s].resize(mesh_.Degree(s) + 1);
    for (int j = 0; j <= mesh_.Degree(s); ++j) {
      defect_base_[s][j] = row;
      row += kStateDim;
      if (s == 0 || j > 0) {  // a shared node's path rows come with its first segment
        path_base_[mesh_.Offset(s) + j] = row;
        row += kNumPath;
      }
    }
  }
  gamma_row_ = row + 1;  // the heat row, then the flight-path angle row
}

std::array<double, kNodeDim> CavTranscription::NodeVars(const Eigen::VectorXd& z, int k) const {
  std::array<double, kNodeDim> a;
  for (int j = 0; j < kNodeDim; ++j) a[j] = z(Var(k, j));
  return a;
}

void CavTranscription::Bounds(Eigen::VectorXd* x_lo, Eigen::VectorXd* x_up,
                              Eigen::VectorXd* g_lo, Eigen::VectorXd* g_up) const {
  const CavParameters& p = params_;
  const int n = NumVariables(), m = NumConstraints(), last = num_nodes_ - 1;
  x_lo->resize(n);
  x_up->resize(n);
  std::array<double, kNodeDim> bound{};  // symmetric bounds, canonical (spec §4)
  for (int j = 0; j < 3; ++j) bound[j] = p.position_bound / units_.length;
  for (int j = 3; j < 6; ++j) bound[j] = p.velocity_bound / units_.velocity;
  bound[kSigma] = p.sigma_bound;
  bound[kStateDim + kUAlpha] = ctx_.u_alpha_max;
  bound[kStateDim + kUSigma] = ctx_.u_sigma_max;
  for (int k = 0; k < num_nodes_; ++k) {
    for (int j = 0; j < kNodeDim; ++j) {
      (*x_lo)(Var(k, j)) = -bound[j];
      (*x_up)(Var(k, j)) = bound[j];
    }
    (*x_lo)(Var(k, kAlpha)) = p.alpha_min;
    (*x_up)(Var(k, kAlpha)) = p.alpha_max;
  }
  // Boundary conditions as fixed bounds (spec §3, §6).
  for (int j = 0; j < 3; ++j) {
    (*x_lo)(Var(0, j)) = (*x_up)(Var(0, j)) = p.r0(j) / units_.length;
    (*x_lo)(Var(0, 3 + j)) = (*x_up)(Var(0, 3 + j)) = p.v0(j) / units_.velocity;
    (*x_lo)(Var(last, j)) = (*x_up)(Var(last, j)) = p.rf(j) / units_.length;
  }
  if (p.target_miss_weight > 0)  // closest approach: r(tf) anywhere at |rf|
    for (int j = 0; j < 3; ++j) {
      (*x_lo)(Var(last, j)) = -bound[j];
      (*x_up)(Var(last, j)) = bound[j];
    }
  (*x_lo)(Var(last, kAlpha)) = (*x_up)(Var(last, kAlpha)) = p.alpha_f;
  if (p.alpha0) (*x_lo)(Var(0, kAlpha)) = (*x_up)(Var(0, kAlpha)) = *p.alpha0;
  if (p.sigma0) (*x_lo)(Var(0, kSigma)) = (*x_up)(Var(0, kSigma)) = *p.sigma0;
  (*x_lo)(TfIndex()) = p.tf_min / units_.time;
  (*x_up)(TfIndex()) = p.tf_max / units_.time;
  for (int v = TfIndex() + 1; v < n; ++v) {  // zero modes are free
    (*x_lo)(v) = -kInf;
    (*x_up)(v) = kInf;
  }

  g_lo->resize(m);
  g_up->resize(m);
  for (int s = 0; s < mesh_.NumSegments(); ++s)
    for (int j = 0; j <= mesh_.Degree(s); ++j)
      for (int i = 0; i < kStateDim; ++i)
        (*g_lo)(DefectRow(s, j, i)) = (*g_up)(DefectRow(s, j, i)) = 0.0;
  for (int k = 0; k < num_nodes_; ++k) {
    (*g_lo)(PathRow(k, kPathRadius)) = 1.0;  // |r| >= Re
    (*g_up)(PathRow(k, kPathRadius)) = p.position_bound / units_.length;
    (*g_lo)(PathRow(k, kPathSpeed)) = p.speed_min / units_.velocity;
    (*g_up)(PathRow(k, kPathSpeed)) = p.velocity_bound / units_.velocity;
    (*g_lo)(PathRow(k, kPathQ)) = ctx_.q_scale * p.q_min / units_.pressure;
    (*g_up)(PathRow(k, kPathQ)) = kInf;
    (*g_lo)(PathRow(k, kPathAccel)) = 0.0;
    (*g_up)(PathRow(k, kPathAccel)) = p.accel_max_g;  // row is in g0
  }
  if (p.relax_initial_path)
    for (int i = 0; i < kNumPath; ++i) {
      (*g_lo)(PathRow(0, i)) = -kInf;
      (*g_up)(PathRow(0, i)) = kInf;
    }
  if (p.target_miss_weight > 0)
    (*g_lo)(PathRow(last, kPathRadius)) = (*g_up)(PathRow(last, kPathRadius)) =
        p.rf.norm() / units_.length;
  // V(tf) through the last node's speed constraint (spec §6).
  (*g_lo)(PathRow(last, kPathSpeed)) = (p.speed_f - p.speed_f_window) / units_.velocity;
  (*g_up)(PathRow(last, kPathSpeed)) = (p.speed_f + p.speed_f_window) / units_.velocity;
  (*g_lo)(HeatRow()) = -kInf;
  // The lowest-heat-load problem puts Q in the cost instead.
  (*g_up)(HeatRow()) =
      p.heat_load_max && !(p.heat_load_weight > 0) ? *p.heat_load_max / kHeatRowJM2 : kInf;
  (*g_lo)(GammaRow()) = std::sin(std::max(p.gamma_f - p.gamma_f_window, -M_PI / 2));
  (*g_up)(GammaRow()) = std::sin(std::min(p.gamma_f + p.gamma_f_window, M_PI / 2));
}

double CavTranscription::Cost(const Eigen::VectorXd& z) const {
  const double h = 0.5 * z(TfIndex());
  double sum = 0.0;
  for (int k = 0; k < num_nodes_; ++k) {
    const auto v = NodeVars(z, k);
    const auto t = CostTerms(v, ctx_);
    sum += node_weight_[k] * (ctx_.k1 * t[0] + ctx_.k2 * t[1] + ctx_.k3 * t[2]);
  }
  return h * sum + MissCost(z) + HeatCost(z);  // spec Eq. 4.20
}

double CavTranscription::HeatCost(const Eigen::VectorXd& z) const {
  if (!(params_.heat_load_weight > 0)) return 0.0;
  double heat = 0.0;
  for (int k = 0; k < num_nodes_; ++k)
    heat += node_weight_[k] * EvaluateNode(NodeVars(z, k), ctx_).heat_rate;
  return params_.heat_load_weight * 0.5 * z(TfIndex()) * heat;  // Q as the heat row, spec §6
}

double CavTranscription::MissCost(const Eigen::VectorXd& z) const {
  if (!(params_.target_miss_weight > 0)) return 0.0;
  double d2 = 0.0;
  for (int j = 0; j < 3; ++j) {
    const double d = z(Var(num_nodes_ - 1, j)) - params_.rf(j) / units_.length;
    d2 += d * d;
  }
  return params_.target_miss_weight * d2;
}

void CavTranscription::CostGradient(const Eigen::VectorXd& z, Eigen::VectorXd* grad) const {
  grad->setZero(NumVariables());
  const double h = 0.5 * z(TfIndex());
  double sum = 0.0;
  for (int k = 0; k < num_nodes_; ++k) {
    const double w = node_weight_[k];
    const double ea = (z(Var(k, kAlpha)) - ctx_.alpha_hat) / ctx_.half_alpha_max;
    const double ua = z(Var(k, kStateDim + kUAlpha)) / ctx_.u_alpha_max;
    const double us = z(Var(k, kStateDim + kUSigma)) / ctx_.u_sigma_max;
    sum += w * (ctx_.k1 * ea * ea + ctx_.k2 * ua * ua + ctx_.k3 * us * us);
    (*grad)(Var(k, kAlpha)) = h * w * 2.0 * ctx_.k1 * ea / ctx_.half_alpha_max;
    (*grad)(Var(k, kStateDim + kUAlpha)) = h * w * 2.0 * ctx_.k2 * ua / ctx_.u_alpha_max;
    (*grad)(Var(k, kStateDim + kUSigma)) = h * w * 2.0 * ctx_.k3 * us / ctx_.u_sigma_max;
  }
  (*grad)(TfIndex()) = 0.5 * sum;
  if (params_.target_miss_weight > 0)
    for (int j = 0; j < 3; ++j) {
      const int v = Var(num_nodes_ - 1, j);
      (*grad)(v) = 2.0 * params_.target_miss_weight * (z(v) - params_.rf(j) / units_.length);
    }
  if (params_.heat_load_weight > 0) {  // the heat row's gradient, as JacobianValues writes it
    using J1 = Jet1<kNodeDim>;
    const double wq = params_.heat_load_weight;
    double heat = 0.0;
    for (int k = 0; k < num_nodes_; ++k) {
      const J1 q = EvaluateNode(Seed<J1>(NodeVars(z, k)), ctx_).heat_rate;
      for (int j = 0; j < 6; ++j) (*grad)(Var(k, j)) += wq * h * node_weight_[k] * q.g[j];
      heat += node_weight_[k] * q.v;
    }
    (*grad)(TfIndex()) += wq * 0.5 * heat;
  }
}

void CavTranscription::Constraints(const Eigen::VectorXd& z, Eigen::VectorXd* g) const {
  g->resize(NumConstraints());
  const double tf = z(TfIndex());
  const double h = 0.5 * tf;
  std::vector<NodeValues<double>> nodes(num_nodes_);
  double heat = 0.0;
  for (int k = 0; k < num_nodes_; ++k) {
    nodes[k] = EvaluateNode(NodeVars(z, k), ctx_);
    for (int p = 0; p < kNumPath; ++p) (*g)(PathRow(k, p)) = nodes[k].path[p];
    heat += node_weight_[k] * nodes[k].heat_rate;
  }
  for (int s = 0; s < mesh_.NumSegments(); ++s) {  // spec §6: D x - h_s f = 0
    const int m = mesh_.Degree(s) + 1, o = mesh_.Offset(s);
    const double hs = 0.5 * tf * mesh_.Fraction(s);
    Eigen::MatrixXd xs(m, kStateDim);
    for (int k = 0; k < m; ++k)
      for (int i = 0; i < kStateDim; ++i) xs(k, i) = z(Var(o + k, i));
    const Eigen::MatrixXd dx = grids_[s].d * xs;
    for (int k = 0; k < m; ++k)
      for (int i = 0; i < kStateDim; ++i)
        (*g)(DefectRow(s, k, i)) = dx(k, i) - hs * nodes[o + k].f[i];
    if (num_zero_modes_)
      for (int k = 0; k < m; ++k)
        for (int i = 0; i < kStateDim; ++i)
          (*g)(DefectRow(s, k, i)) -= z(ZeroModeIndex(s, i)) * grids_[s].legendre(k);
  }
  (*g)(HeatRow()) = h * heat;
  State<double> xf;
  for (int i = 0; i < kStateDim; ++i) xf[i] = z(Var(num_nodes_ - 1, i));
  (*g)(GammaRow()) = SinFlightPathAngle(xf);
}

void CavTranscription::BuildPatterns() {
  const int tf = TfIndex();
  auto add = [](SparsityPattern& s, int r, int c) {
    s.rows.push_back(r);
    s.cols.push_back(c);
  };
  // The order here is the order JacobianValues writes in.
  for (int s = 0; s < mesh_.NumSegments(); ++s) {
    const int m = mesh_.Degree(s) + 1, o = mesh_.Offset(s);
    for (int k = 0; k < m; ++k) {
      for (int i = 0; i < kStateDim; ++i) {
        const int row = DefectRow(s, k, i);
        for (int l = 0; l < m; ++l)
          if (l != k) add(jac_, row, Var(o + l, i));
        for (int j : DefectDeps(i)) add(jac_, row, Var(o + k, j));
        add(jac_, row, tf);
        if (num_zero_modes_) add(jac_, row, ZeroModeIndex(s, i));
      }
      if (s == 0 || k > 0)
        for (int p = 0; p < kNumPath; ++p)
          for (int j : PathDeps(p)) add(jac_, PathRow(o + k, p), Var(o + k, j));
    }
  }
  for (int k = 0; k < num_nodes_; ++k)
    for (int j = 0; j < 6; ++j) add(jac_, HeatRow(), Var(k, j));
  add(jac_, HeatRow(), tf);
  for (int j = 0; j < 6; ++j) add(jac_, GammaRow(), Var(num_nodes_ - 1, j));

  // Hessian: a dense 10x10 lower triangle per node plus the tf row; tf enters
  // the Lagrangian only linearly, so (tf, tf) is structurally zero.
  for (int k = 0; k < num_nodes_; ++k) {
    for (int i = 0; i < kNodeDim; ++i)
      for (int j = 0; j <= i; ++j) add(hess_, Var(k, i), Var(k, j));
    for (int j = 0; j < kNodeDim; ++j) add(hess_, tf, Var(k, j));
  }
}

void CavTranscription::JacobianValues(const Eigen::VectorXd& z, double* values) const {
  using J1 = Jet1<kNodeDim>;
  const double tf = z(TfIndex());
  const double h = 0.5 * tf;
  std::vector<NodeValues<J1>> nodes(num_nodes_);
  for (int k = 0; k < num_nodes_; ++k) nodes[k] = EvaluateNode(Seed<J1>(NodeVars(z, k)), ctx_);
  int e = 0;
  for (int s = 0; s < mesh_.NumSegments(); ++s) {
    const int m = mesh_.Degree(s) + 1, o = mesh_.Offset(s);
    const double frac = mesh_.Fraction(s), hs = 0.5 * tf * frac;
    const Eigen::MatrixXd& d = grids_[s].d;
    for (int k = 0; k < m; ++k) {
      const NodeValues<J1>& n = nodes[o + k];
      for (int i = 0; i < kStateDim; ++i) {
        for (int l = 0; l < m; ++l)
          if (l != k) values[e++] = d(k, l);
        for (int j : DefectDeps(i)) values[e++] = (j == i ? d(k, k) : 0.0) - hs * n.f[i].g[j];
        values[e++] = -0.5 * frac * n.f[i].v;
        if (num_zero_modes_) values[e++] = -grids_[s].legendre(k);
      }
      if (s == 0 || k > 0)
        for (int p = 0; p < kNumPath; ++p)
          for (int j : PathDeps(p)) values[e++] = n.path[p].g[j];
    }
  }
  double heat = 0.0;
  for (int k = 0; k < num_nodes_; ++k) {
    const double w = node_weight_[k];
    for (int j = 0; j < 6; ++j) values[e++] = h * w * nodes[k].heat_rate.g[j];
    heat += w * nodes[k].heat_rate.v;
  }
  values[e++] = 0.5 * heat;
  State<J1> xf;
  const auto zf = Seed<J1>(NodeVars(z, num_nodes_ - 1));
  for (int i = 0; i < kStateDim; ++i) xf[i] = zf[i];
  const J1 sg = SinFlightPathAngle(xf);
  for (int j = 0; j < 6; ++j) values[e++] = sg.g[j];
}

void CavTranscription::HessianValues(const Eigen::VectorXd& z, double obj_factor,
                                     const Eigen::VectorXd& lambda, double* values) const {
  HessianValues(z, obj_factor, lambda, values,
                [](int n, const std::function<void(int, int)>& body) { body(0, n); });
}

void CavTranscription::HessianValues(const Eigen::VectorXd& z, double obj_factor,
                                     const Eigen::VectorXd& lambda, double* values,
                                     const ParallelFor& parallel) const {
  using J2 = Jet2<kNodeDim>;
  const double h = 0.5 * z(TfIndex());
  // The lowest-heat-load term is the heat row weighted as a multiplier.
  const double lam_heat = lambda(HeatRow()) + obj_factor * params_.heat_load_weight;
  // Each node's defect multipliers, weighted by the fraction of their
  // segment (h_s = h * fraction); a shared node has two sets.
  Eigen::MatrixXd lam_f = Eigen::MatrixXd::Zero(num_nodes_, kStateDim);
  for (int s = 0; s < mesh_.NumSegments(); ++s)
    for (int j = 0; j <= mesh_.Degree(s); ++j)
      for (int i = 0; i < kStateDim; ++i)
        lam_f(mesh_.Offset(s) + j, i) += mesh_.Fraction(s) * lambda(DefectRow(s, j, i));
  // Each node's entries: its lower triangle, then its column of tf.
  constexpr int kPerNode = kNodeDim * (kNodeDim + 1) / 2 + kNodeDim;
  parallel(num_nodes_, [&](int begin, int end) {
    for (int k = begin; k < end; ++k) {
      int e = k * kPerNode;
      const double w = node_weight_[k];
      const auto zk = Seed<J2>(NodeVars(z, k));
      const NodeValues<J2> n = EvaluateNode(zk, ctx_);
      // psi is multiplied by tf/2 in the Lagrangian; pi is not (see header).
      J2 psi = (obj_factor * w) * n.integrand + (lam_heat * w) * n.heat_rate;
      for (int i = 0; i < kStateDim; ++i) psi = psi - lam_f(k, i) * n.f[i];
      J2 pi(0.0);
      for (int p = 0; p < kNumPath; ++p) pi = pi + lambda(PathRow(k, p)) * n.path[p];
      if (k == num_nodes_ - 1) {
        State<J2> x;
        for (int i = 0; i < kStateDim; ++i) x[i] = zk[i];
        pi = pi + lambda(GammaRow()) * SinFlightPathAngle(x);
      }
      // The miss term's Hessian, 2 w I on the last node's position.
      const double miss = k == num_nodes_ - 1 ? 2.0 * obj_factor * params_.target_miss_weight : 0.0;
      for (int i = 0; i < kNodeDim; ++i)
        for (int j = 0; j <= i; ++j)
          values[e++] = h * psi.Hess(i, j) + pi.Hess(i, j) + (i == j && i < 3 ? miss : 0.0);
      for (int j = 0; j < kNodeDim; ++j) values[e++] = 0.5 * psi.g[j];
    }
  });
}

Eigen::VectorXd CavTranscription::Sample(const Trajectory& trajectory) const {
  const double tf = trajectory.FinalTime();
  Eigen::VectorXd z(NumVariables());
  for (int k = 0; k < num_nodes_; ++k) {
    const NodeVector v = trajectory.At(0.5 * (node_tau_(k) + 1.0) * tf);
    for (int j = 0; j < kNodeDim; ++j) z(Var(k, j)) = v(j) * to_canonical_[j];
  }
  z(TfIndex()) = tf / units_.time;
  for (int v = TfIndex() + 1; v < NumVariables(); ++v) z(v) = 0.0;
  return z;
}

Eigen::MatrixXd CavTranscription::ValuesAtNodes(const Eigen::VectorXd& z) const {
  Eigen::MatrixXd values(num_nodes_, kNodeDim);
  for (int k = 0; k < num_nodes_; ++k)
    for (int j = 0; j < kNodeDim; ++j) values(k, j) = z(Var(k, j)) / to_canonical_[j];
  return values;
}

LglTrajectory CavTranscription::Decode(const Eigen::VectorXd& z) const {
  return LglTrajectory(mesh_, FinalTime(z), ValuesAtNodes(z));
}

}  // namespace cavopt

namespace cavopt {

NlpBlockStructure CavTranscription::BlockStructure() const {
  NlpBlockStructure b;
  const int segments = mesh_.NumSegments();
  b.segments.resize(segments);
  b.separators.resize(segments - 1);
  auto add_node = [&](NlpBlockStructure::Block* block, int node) {
    for (int j = 0; j < kNodeDim; ++j) block->variables.push_back(Var(node, j));
    for (int p = 0; p < kNumPath; ++p) block->rows.push_back(PathRow(node, p));
  };
  for (int s = 0; s < segments; ++s) {
    NlpBlockStructure::Block& seg = b.segments[s];
    const int first = s == 0 ? 0 : 1, last = mesh_.Degree(s) - (s + 1 < segments ? 1 : 0);
    for (int j = first; j <= last; ++j) add_node(&seg, mesh_.Offset(s) + j);
    if (num_zero_modes_)
      for (int i = 0; i < kStateDim; ++i) seg.variables.push_back(ZeroModeIndex(s, i));
    for (int j = 0; j <= mesh_.Degree(s); ++j)
      for (int i = 0; i < kStateDim; ++i) seg.rows.push_back(DefectRow(s, j, i));
    if (s + 1 < segments) add_node(&b.separators[s], mesh_.Offset(s + 1));
  }
  b.border.variables = {TfIndex()};
  b.border.rows = {HeatRow(), GammaRow()};
  for (NlpBlockStructure::Block& seg : b.segments) {
    std::sort(seg.variables.begin(), seg.variables.end());
    std::sort(seg.rows.begin(), seg.rows.end());
  }
  return b;
}

}  // namespace cavopt
