#include "core/nlp_structure.hpp"

namespace cavopt {

namespace {

// Which block an index belongs to: segment s is 2 s, separator s is 2 s + 1
// (so a segment's neighbours are +-1 away), the border is -2; -1 = none.
constexpr int kBorder = -2;
constexpr int kNone = -1;

bool Assign(const std::vector<int>& indices, int block, int count, const char* what,
            std::vector<int>* owner, std::string* why) {
  for (int i : indices) {
    if (i < 0 || i >= count) {
      if (why) *why = std::string(what) + " " + std::to_string(i) + " is out of range";
      return false;
    }
    if ((*owner)[i] != kNone) {
      if (why) *why = std::string(what) + " " + std::to_string(i) + " is in two blocks";
      return false;
    }
    (*owner)[i] = block;
  }
  return true;
}

// Two blocks may share a matrix entry if one is the border or they are the
// same block or adjacent in the chain segment, separator, segment, ...
bool MayCouple(int a, int b) {
  if (a == kBorder || b == kBorder) return true;
  return a == b || a - b == 1 || b - a == 1;
}

bool CheckEntries(const SparsityPattern& p, const std::vector<int>& row_owner,
                  const std::vector<int>& col_owner, const char* what, std::string* why) {
  for (int e = 0; e < p.NumNonZeros(); ++e)
    if (!MayCouple(row_owner[p.rows[e]], col_owner[p.cols[e]])) {
      if (why)
        *why = std::string(what) + " entry (" + std::to_string(p.rows[e]) + ", " +
               std::to_string(p.cols[e]) + ") couples blocks the structure keeps apart";
      return false;
    }
  return true;
}

}  // namespace

bool NlpBlockStructure::IsConsistent(int num_variables, int num_rows,
                                     const SparsityPattern& jacobian,
                                     const SparsityPattern& hessian, std::string* why) const {
  std::vector<int> var_owner(num_variables, kNone), row_owner(num_rows, kNone);
  auto assign = [&](const Block& b, int id) {
    return Assign(b.variables, id, num_variables, "variable", &var_owner, why) &&
           Assign(b.rows, id, num_rows, "row", &row_owner, why);
  };
  for (size_t s = 0; s < segments.size(); ++s)
    if (!assign(segments[s], 2 * static_cast<int>(s))) return false;
  if (separators.size() + 1 != segments.size() && !(segments.empty() && separators.empty())) {
    if (why) *why = "separators: need one fewer than segments";
    return false;
  }
  for (size_t s = 0; s < separators.size(); ++s)
    if (!assign(separators[s], 2 * static_cast<int>(s) + 1)) return false;
  if (!assign(border, kBorder)) return false;
  for (int i = 0; i < num_variables; ++i)
    if (var_owner[i] == kNone) {
      if (why) *why = "variable " + std::to_string(i) + " is in no block";
      return false;
    }
  for (int i = 0; i < num_rows; ++i)
    if (row_owner[i] == kNone) {
      if (why) *why = "row " + std::to_string(i) + " is in no block";
      return false;
    }
  for (int e = 0; e < jacobian.NumNonZeros(); ++e)
    if (jacobian.rows[e] < 0 || jacobian.rows[e] >= num_rows || jacobian.cols[e] < 0 ||
        jacobian.cols[e] >= num_variables) {
      if (why) *why = "Jacobian entry " + std::to_string(e) + " is out of range";
      return false;
    }
  for (int e = 0; e < hessian.NumNonZeros(); ++e)
    if (hessian.rows[e] < 0 || hessian.rows[e] >= num_variables || hessian.cols[e] < 0 ||
        hessian.cols[e] >= num_variables) {
      if (why) *why = "Hessian entry " + std::to_string(e) + " is out of range";
      return false;
    }
  return CheckEntries(jacobian, row_owner, var_owner, "Jacobian", why) &&
         CheckEntries(hessian, var_owner, var_owner, "Hessian", why);
}

}  // namespace cavopt
