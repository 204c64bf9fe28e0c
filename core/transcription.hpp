// What every transcription of an optimal control problem into an Nlp offers
// beyond the Nlp itself (issue 31): its collocation scheme and variable
// layout (so that a stored NLP point says what it is), its mesh, the block
// structure of its Jacobian and Hessian (nlp_structure.hpp), and the passage
// between decision vectors and SI trajectories. The LGL transcription of the
// CAV is one (cav_transcription.hpp); a solver, a KKT factorization or the
// store that needs only these facts takes a Transcription.
#pragma once

#include <Eigen/Core>

#include "core/mesh.hpp"
#include "core/nlp.hpp"
#include "core/nlp_structure.hpp"
#include "core/segmented_interpolant.hpp"

namespace cavopt {

/// The collocation scheme of a transcription, as stored beside its points.
enum class CollocationScheme {
  kLgl,          // Legendre-Gauss-Lobatto collocation at every node (spec §6)
  kTrapezoidal,  // trapezoidal collocation (tests' toy problems)
};
const char* ToString(CollocationScheme s);

class Transcription : public Nlp {
 public:
  virtual CollocationScheme Scheme() const = 0;
  /// The variable and row layout's version within its scheme: a stored point
  /// of another version cannot be read as one of this.
  virtual int LayoutVersion() const = 0;
  virtual const Mesh& mesh() const = 0;
  virtual int NumNodes() const = 0;
  /// Index of the free final time in the decision vector.
  virtual int TfIndex() const = 0;
  /// Which variables and rows belong to which segment, and the border.
  virtual NlpBlockStructure BlockStructure() const = 0;
  /// The SI values z stands for at the mesh's nodes: one row per node, in
  /// the problem's own columns (the CAV's: kNodeDim, as LglTrajectory).
  virtual Eigen::MatrixXd ValuesAtNodes(const Eigen::VectorXd& z) const = 0;
  /// The SI final time z stands for.
  virtual double FinalTime(const Eigen::VectorXd& z) const = 0;
};

/// A decision vector of any transcription as functions of time: its node
/// values' interpolant over the mesh (per segment, the polynomial through
/// the segment's nodes) and tf. A problem's own trajectory type (the CAV's
/// LglTrajectory) gives the columns their meaning.
class DecodedSolution {
 public:
  DecodedSolution(const Transcription& transcription, const Eigen::VectorXd& z);
  double FinalTime() const { return tf_; }
  /// The values at t in [0, FinalTime()] (clamped).
  Eigen::VectorXd At(double t) const;
  const Mesh& mesh() const { return interp_.mesh(); }

 private:
  double tf_;
  SegmentedInterpolant interp_;
};

}  // namespace cavopt
