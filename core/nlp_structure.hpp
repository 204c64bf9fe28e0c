// The block structure of a transcribed NLP (issue 31): which variables and
// rows belong to which segment of the mesh, which variables two adjacent
// segments share, and which variables and rows couple everything (a free
// final time, an integral constraint). A structured KKT factorization
// (issue 32) eliminates the segments independently and the border last; a
// generic one can ignore it. It knows nothing of the vehicle or of a solver.
#pragma once

#include <string>
#include <vector>

#include "core/nlp.hpp"

namespace cavopt {

struct NlpBlockStructure {
  /// Variable and row indices of one part of the NLP, ascending.
  struct Block {
    std::vector<int> variables;
    std::vector<int> rows;
  };
  /// Segment s's own variables (nodes not shared with a neighbour, its
  /// segment-local variables) and rows (its collocation rows, the path rows
  /// of its own nodes).
  std::vector<Block> segments;
  /// Between segment s and s + 1 (K - 1 of them): the shared node's
  /// variables and the rows that touch only them (its path rows).
  std::vector<Block> separators;
  /// Variables every segment's rows may touch (tf) and rows that may touch
  /// any variable (integrals over the whole trajectory, terminal conditions).
  Block border;

  /// Each variable of `num_variables` and each row of `num_rows` is in
  /// exactly one block, and every entry of `jacobian` (rows x variables) and
  /// `hessian` (variables x variables) couples only what the structure says
  /// may couple: a segment with itself, its two separators and the border; a
  /// separator with itself, its two segments and the border. Otherwise false
  /// with the first offending index or entry in `why`.
  bool IsConsistent(int num_variables, int num_rows, const SparsityPattern& jacobian,
                    const SparsityPattern& hessian, std::string* why) const;
};

}  // namespace cavopt
