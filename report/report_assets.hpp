// The report page's own script and style (assets/report.js, assets/report.css),
// compiled into the program so a report needs no file of ours at hand.
#pragma once

namespace cavopt {
extern const char* const kReportJs;
extern const char* const kReportCss;
}  // namespace cavopt
