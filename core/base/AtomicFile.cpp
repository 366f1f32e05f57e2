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

namespace {

Status writeText(const std::string& tmp, const std::string& text, const std::string& path) {
  std::ofstream out(tmp);
  out << text;
  if (!out.flush()) return ioError("cannot write " + path);
  return ok();
}

}  // namespace

Status writeTextFile(const std::string& path, const std::string& text) {
  return writeAtomically(path, [&](const std::string& tmp) { return writeText(tmp, text, path); });
}

FileSet::~FileSet() {
  if (committed_) return;
  std::error_code ec;
  for (const auto& [tmp, target] : files_) fs::remove(tmp, ec);
  for (auto f = folders_.rbegin(); f != folders_.rend(); ++f) fs::remove(*f, ec);  // only if left empty
}

Status FileSet::makeFolder(const std::string& folder) {
  std::vector<std::string> missing;
  for (fs::path f = fs::absolute(folder); !f.empty() && !fs::exists(f); f = f.parent_path()) {
    missing.insert(missing.begin(), f.string());
    if (f == f.parent_path()) break;
  }
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec || !fs::is_directory(folder))
    return ioError("cannot create " + folder + (ec ? ": " + ec.message() : std::string(": not a folder")));
  folders_.insert(folders_.end(), missing.begin(), missing.end());
  return ok();
}

Result<std::string> FileSet::stage(const std::string& path) {
  const fs::path target(path);
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) return badInput("cannot write " + path + ": folder " + dir.string() + " does not exist");
  const std::string tmp = (dir / (".staged-" + std::to_string(getpid()) + "-" + target.filename().string())).string();
  files_.emplace_back(tmp, path);
  return tmp;
}

Status FileSet::stageText(const std::string& path, const std::string& text) {
  auto tmp = stage(path);
  if (!tmp) return tmp.error();
  return writeText(*tmp, text, path);
}

Status FileSet::commit() {
  std::error_code ec;
  for (const auto& [tmp, target] : files_) {
    if (!fs::is_regular_file(tmp, ec)) return ioError("cannot write " + target + ": it was not written");
    // Checked for all before any is renamed: a folder in the way would fail the set half-way.
    if (fs::is_directory(target, ec)) return ioError("cannot write " + target + ": a folder of that name exists");
  }
  for (const auto& [tmp, target] : files_) {
    fs::rename(tmp, target, ec);
    if (ec) return ioError("cannot write " + target + ": " + ec.message());
  }
  committed_ = true;
  return ok();
}

}  // namespace osteo
