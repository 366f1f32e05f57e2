#include "Args.h"


namespace osteo::cli {

Result<Args> Args::parse(const std::vector<std::string>& argv, const std::set<std::string>& options,
                         const std::set<std::string>& switches, const std::set<std::string>& repeatable) {
  Args a;
  for (size_t i = 0; i < argv.size(); ++i) {
    const std::string& s = argv[i];
    if (s.rfind("--", 0) != 0 || s == "--") {
      a.positional_.push_back(s);
      continue;
    }
    const std::string name = s.substr(2);
    if (switches.count(name)) {
      a.switches_.insert(name);
    } else if (options.count(name)) {
      if (i + 1 >= argv.size()) return badInput("option --" + name + " needs a value");
      if (a.values_.count(name) && !repeatable.count(name)) return badInput("option --" + name + " is given twice");
      a.values_.emplace(name, argv[++i]);
    } else {
      return badInput("unknown option --" + name);
    }
  }
  return a;
}

std::string Args::get(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second;
}

std::vector<std::string> Args::all(const std::string& name) const {
  std::vector<std::string> out;
  auto [b, e] = values_.equal_range(name);
  for (auto it = b; it != e; ++it) out.push_back(it->second);
  return out;
}

}  // namespace osteo::cli
