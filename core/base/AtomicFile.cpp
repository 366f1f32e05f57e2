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

}  // namespace osteo
