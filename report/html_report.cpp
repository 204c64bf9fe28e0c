#include "report/html_report.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "report/report_assets.hpp"
#include "results_schema/replace_file.hpp"

namespace cavopt {

std::string ReportOptions::DefaultPlottingLibrary() {
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (error) return CAVOPT_PLOTLY_BUNDLE;  // no /proc: the bare name, reported missing
  return (self.parent_path() / CAVOPT_ASSETS_FROM_BIN / CAVOPT_PLOTLY_BUNDLE).lexically_normal().string();
}

bool ReportOptions::IsValid(std::string* why) const {
  auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (plotting_library.empty()) return fail("plotting_library must name a file");
  if (max_log_lines < 0) return fail("max_log_lines must be >= 0");
  if (max_flight_points < 2) return fail("max_flight_points must be >= 2");
  return true;
}

std::string ReportSummary::ToString() const {
  char line[256];
  std::snprintf(line, sizeof line,
                "%d studies, %d cases (%d trajectories, %d flights, %d failed); %.1f MB"
                " (data %.1f MB) in %.2f s\n",
                counts.studies, counts.cases, counts.trajectories, counts.flights,
                counts.failures, static_cast<double>(bytes) / 1e6,
                static_cast<double>(data_bytes) / 1e6, seconds);
  return line;
}

namespace {
std::string ReadFile(const std::string& path, const char* what) {
  // Only a regular file of a plausible size: /dev/zero was read forever
  // (issue 33, item 9). Plotly's full bundle is ~4.6 MB.
  constexpr std::uintmax_t kMaxBytes = 64u << 20;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec))
    throw std::runtime_error(std::string(what) + " " + path + " is not a regular file");
  if (std::filesystem::file_size(path, ec) > kMaxBytes)
    throw std::runtime_error(std::string(what) + " " + path + " is larger than 64 MB");
  std::ifstream f(path, std::ios::binary);
  if (!f) {
    throw std::runtime_error(std::string("cannot read ") + what + " " + path);
  }
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

// Text inside <script>: a "</" would end the element early. In JSON and in
// a JavaScript string "<\/" means the same characters.
std::string ScriptSafe(const std::string& text) {
  std::string out;
  out.reserve(text.size() + text.size() / 1000);
  for (size_t i = 0; i < text.size(); ++i) {
    out += text[i];
    if (text[i] == '<' && i + 1 < text.size() && text[i + 1] == '/') out += '\\';
  }
  return out;
}

std::string HtmlEscape(const std::string& s) {
  std::string out;
  for (char ch : s) {
    switch (ch) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += ch;
    }
  }
  return out;
}
}  // namespace

// The data element's text: every '<' (only ever inside a JSON string) as
// \u003c, so that neither "</script>" nor "<!--" (which with a later
// "<script" keeps the element open: issue 33, item 5) can appear in it.
std::string DataJson(const nlohmann::json& data) {
  const std::string json = data.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  std::string out;
  out.reserve(json.size() + json.size() / 100);
  for (char ch : json) {
    if (ch == '<') out += "\\u003c";
    else out += ch;
  }
  return out;
}

std::string HtmlPage(const std::string& title, const std::string& data_json,
                     const std::string& plotting_js) {
  std::string page;
  page += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  // Nothing may load from anywhere: the page carries all it shows.
  page += "<meta http-equiv=\"Content-Security-Policy\" content=\"default-src 'none';"
          " script-src 'unsafe-inline'; style-src 'unsafe-inline';"
          " img-src data: blob:; font-src data:\">\n";
  page += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  page += "<meta name=\"generator\" content=\"cavopt report\">\n";
  page += "<title>" + HtmlEscape(title) + "</title>\n<style>\n" + std::string(kReportCss) +
          "</style>\n</head>\n<body>\n<div id=\"app\"><p>Loading the report...</p></div>\n";
  page += "<script id=\"cavopt-data\" type=\"application/json\">" + data_json + "</script>\n";
  page += "<script>\n" + ScriptSafe(plotting_js) + "\n</script>\n";
  page += "<script>\n" + ScriptSafe(std::string(kReportJs)) + "\n</script>\n</body>\n</html>\n";
  return page;
}

void WriteReport(const ReportOptions& options, const std::string& db_path, std::ostream& out,
                 ReportSummary* summary) {
  const auto start = std::chrono::steady_clock::now();
  std::string why;
  if (!options.IsValid(&why)) throw std::invalid_argument("report options: " + why);
  if (!std::filesystem::exists(options.plotting_library)) {
    throw std::runtime_error("the plotting library " + options.plotting_library +
                             " is missing: cavopt reads it from " CAVOPT_ASSETS_FROM_BIN
                             " beside its program, where cmake --install puts it (a build copies it"
                             " from report/node_modules: scripts/install-deps.sh), or name it with"
                             " --plotting-library");
  }
  const std::string plotting = ReadFile(options.plotting_library, "the plotting library");
  const ResultsReader reader(db_path);
  ReportDataOptions o;
  o.study = options.study;
  o.log_folder = std::filesystem::absolute(db_path).parent_path().string();
  o.max_log_lines = options.max_log_lines;
  o.max_flight_points = options.max_flight_points;
  ReportDataCounts counts;
  nlohmann::json data = ReportData(reader, o, &counts);
  const std::string file = std::filesystem::path(db_path).filename().string();
  const std::string title = options.title.empty() ? "cavopt report: " + file : options.title;
  data["database"] = std::filesystem::absolute(db_path).lexically_normal().string();
  data["title"] = title;
  data["study_filter"] = options.study;
  data["generated_at"] = UtcNow();
  data["program"] = std::string("cavopt ") + CAVOPT_VERSION;
  const std::string data_json = DataJson(data);
  const std::string page = HtmlPage(title, data_json, plotting);
  out << page;
  if (!out) throw std::runtime_error("cannot write the report");
  if (summary) {
    summary->counts = counts;
    summary->bytes = page.size();
    summary->data_bytes = data_json.size();
    summary->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  }
}

void WriteReport(const ReportOptions& options, const std::string& db_path,
                 const std::string& output_path, ReportSummary* summary) {
  ReplaceFile(
      output_path, [&](std::ostream& f) { WriteReport(options, db_path, f, summary); }, {db_path});
}

}  // namespace cavopt
