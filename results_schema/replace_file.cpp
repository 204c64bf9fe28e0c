#include "results_schema/replace_file.hpp"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace cavopt {

void ReplaceFile(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = path + ".partial";
  try {
    std::ofstream f(tmp, std::ios::binary);
    if (!f) throw std::runtime_error("cannot write " + tmp);
    write(f);
    f.close();
    if (!f) throw std::runtime_error("cannot write " + tmp);
    std::filesystem::rename(tmp, path);
  } catch (...) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace cavopt
