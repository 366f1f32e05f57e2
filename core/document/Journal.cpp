#include "document/Journal.h"
#include "base/JsonText.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

namespace osteo::document {

Status Journal::append(const nlohmann::json& record) {
  const std::string line = jsonText(record) + "\n";
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return ioError("cannot write the journal " + path_);
  const bool written = ::write(fd, line.data(), line.size()) == ssize_t(line.size()) && ::fsync(fd) == 0;
  ::close(fd);
  return written ? ok() : ioError("cannot write the journal " + path_);
}

Result<std::vector<nlohmann::json>> Journal::read() const {
  std::vector<nlohmann::json> records;
  std::ifstream in(path_);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      records.push_back(nlohmann::json::parse(line));
    } catch (const std::exception&) {
      break;  // the last line of a process killed mid-write; everything before it is whole
    }
  }
  return records;
}

Status Journal::reset(const nlohmann::json& record) {
  const std::string tmp = path_ + ".new";
  std::error_code ec;
  std::filesystem::remove(tmp, ec);
  if (auto st = Journal(tmp).append(record); !st) return st;
  std::filesystem::rename(tmp, path_, ec);
  return ec ? ioError("cannot replace the journal " + path_ + ": " + ec.message()) : ok();
}

Status Journal::clear() {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
  return ec ? ioError("cannot clear the journal " + path_ + ": " + ec.message()) : ok();
}

bool Journal::empty() const {
  std::error_code ec;
  return !std::filesystem::exists(path_, ec) || std::filesystem::file_size(path_, ec) == 0;
}

}  // namespace osteo::document
