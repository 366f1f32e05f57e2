#include "document/Journal.h"
#include "base/JsonText.h"

#include <fcntl.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>

namespace osteo::document {

Status Journal::append(const nlohmann::json& record) {
  const std::string line = jsonText(record) + "\n";
  const int fd = ::open(path_.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return ioError("cannot write the journal " + path_);
  const bool written = ::write(fd, line.data(), line.size()) == ssize_t(line.size()) && ::fsync(fd) == 0;
  ::close(fd);
  return written ? ok() : ioError("cannot write the journal " + path_);
}

Result<JournalContents> Journal::read() const {
  std::ifstream in(path_, std::ios::binary);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  JournalContents c;
  std::vector<std::string> lines;
  for (size_t start = 0; start < text.size();) {
    const size_t end = text.find('\n', start);
    lines.push_back(text.substr(start, end == std::string::npos ? std::string::npos : end - start));
    if (end == std::string::npos) break;
    start = end + 1;
  }
  const bool torn = !text.empty() && text.back() != '\n';
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].empty()) continue;
    try {
      c.records.push_back(nlohmann::json::parse(lines[i]));
    } catch (const std::exception&) {
      if (torn && i + 1 == lines.size()) break;  // the last write of a killed process
      c.damagedLine = int64_t(i) + 1;
      c.linesLost = int64_t(lines.size() - i);
      break;
    }
  }
  return c;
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
