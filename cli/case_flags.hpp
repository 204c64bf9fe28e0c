// Command-line flags for every case parameter of case/case_spec.hpp: the
// parameter q_min_kpa is the flag --q-min-kpa, and so on.
#pragma once

#include <CLI/CLI.hpp>
#include <map>
#include <memory>
#include <string>

#include "case/case_spec.hpp"

namespace cavopt {

class CaseFlags {
 public:
  /// Adds one flag per case parameter to `command`.
  explicit CaseFlags(CLI::App* command);
  /// The case the given flags describe (defaults elsewhere); false with why
  /// naming the flag if a value is unusable.
  bool ToSpec(CaseSpec* spec, std::string* why) const;

 private:
  struct Entry {
    std::string value;
    bool flag = false;
    CLI::Option* option = nullptr;
  };
  std::map<std::string, std::unique_ptr<Entry>> entries_;  // by parameter name
};

}  // namespace cavopt
