// RFC 4180 field formatting shared by every CSV cavopt writes.
#pragma once

#include <string>
#include <string_view>

namespace cavopt {

/// The field quoted (doubling inner quotes) if it holds a comma, quote, CR or LF.
std::string CsvField(std::string_view text);
/// A double with 17 significant digits: read back, it is the same double.
std::string ExactDouble(double v);

}  // namespace cavopt
