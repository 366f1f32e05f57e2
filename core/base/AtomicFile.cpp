#include "base/AtomicFile.h"

#include <filesystem>
#include <fstream>
#include <unistd.h>

namespace osteo {

namespace fs = std::filesystem;

Status writeAtomically(const std::string& path, const std::function<Status(const std::string& tmp)>& write) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) return badInput("cannot write " + path + ": folder " + dir.string() + " does not exist");
  const fs::path tmp = dir / (".partial-" + std::to_string(getpid()) + "-" + target.filename().string());
  std::error_code ec;
  if (Status s = write(tmp.string()); !s) {
    fs::remove(tmp, ec);
    return s;
  }
  fs::rename(tmp, target, ec);
  if (ec) {
    fs::remove(tmp, ec);
    return ioError("cannot write " + path + ": " + ec.message());
  }
  return ok();
}

Status writeTextFile(const std::string& path, const std::string& text) {
  return writeAtomically(path, [&](const std::string& tmp) -> Status {
    std::ofstream out(tmp);
    out << text;
    if (!out.flush()) return ioError("cannot write " + path);
    return ok();
  });
}

FileSet::~FileSet() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& [tmp, target] : files_) fs::remove(tmp, ec);
}

Result<std::string> FileSet::stage(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) return badInput("cannot write " + path + ": folder " + dir.string() + " does not exist");
  const std::string tmp = (dir / (".staged-" + std::to_string(getpid()) + "-" + target.filename().string())).string();
  files_.emplace_back(tmp, path);
  return tmp;
}

Status FileSet::commit() {
  std::error_code ec;
  for (const auto& [tmp, target] : files_)
    if (!fs::is_regular_file(tmp, ec)) return ioError("cannot write " + target + ": it was not written");
  for (const auto& [tmp, target] : files_) {
    fs::rename(tmp, target, ec);
    if (ec) return ioError("cannot write " + target + ": " + ec.message());
  }
  committed_ = true;
  return ok();
}

}  // namespace osteo
