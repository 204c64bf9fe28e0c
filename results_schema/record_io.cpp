#include "results_schema/record_io.hpp"

namespace cavopt {

void BindField(Statement& s, int index, const FieldValue& value) {
  std::visit(
      [&](const auto& x) {
        using X = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<X, std::monostate>) s.BindNull(index);
        else s.Bind(index, x);
      },
      value);
}

FieldValue ColumnField(const Statement& s, int column) {
  switch (s.ColumnType(column)) {
    case SQLITE_NULL: return std::monostate{};
    case SQLITE_INTEGER: return s.Int(column);
    case SQLITE_FLOAT: return s.Double(column);
    default: return s.Text(column);
  }
}

}  // namespace cavopt
