#include "report/log_excerpt.hpp"

#include <algorithm>
#include <fstream>

namespace cavopt {

std::string LogExcerpt(const std::string& path, int max_lines, bool* found, long max_bytes) {
  std::ifstream f(path, std::ios::binary);
  *found = static_cast<bool>(f);
  if (!f) return "";
  f.seekg(0, std::ios::end);
  const long size = static_cast<long>(f.tellg());
  const long start = std::max(0L, size - max_bytes);
  f.seekg(start);
  std::string text(static_cast<size_t>(size - start), '\0');
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<size_t>(f.gcount()));
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  // Walk back over max_lines line breaks; a partial first line (the read
  // started mid-line) is dropped.
  size_t cut = text.size();
  int lines = 0;
  while (lines < max_lines) {
    const size_t nl = cut == 0 ? std::string::npos : text.rfind('\n', cut - 1);
    if (nl == std::string::npos) {
      cut = start > 0 ? text.find('\n') + 1 : 0;
      if (cut > text.size()) cut = text.size();
      break;
    }
    cut = nl;
    ++lines;
  }
  if (lines == max_lines && cut < text.size() && text[cut] == '\n') ++cut;
  return text.substr(cut);
}

}  // namespace cavopt
