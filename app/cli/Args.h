#pragma once
// A small strict command-line parser: positional arguments, --flag VALUE options (repeatable) and
// --switches. Unknown options are errors, so a typo never silently changes a run.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "base/Result.h"

namespace osteo::cli {

class Args {
 public:
  // `options` take a value, `switches` do not; only `repeatable` options may be given twice.
  static Result<Args> parse(const std::vector<std::string>& argv, const std::set<std::string>& options,
                            const std::set<std::string>& switches, const std::set<std::string>& repeatable = {"bubble", "set"});
  const std::vector<std::string>& positional() const { return positional_; }
  bool has(const std::string& name) const { return values_.count(name) || switches_.count(name); }
  std::string get(const std::string& name, const std::string& fallback = "") const;
  std::vector<std::string> all(const std::string& name) const;

 private:
  std::vector<std::string> positional_;
  std::multimap<std::string, std::string> values_;
  std::set<std::string> switches_;
};

}  // namespace osteo::cli
