#pragma once
// The edit journal: one JSON record per line, appended and flushed to disk (fsync) *before* the edit
// is applied, so that a killed process leaves every edit it made on disk.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"

namespace osteo::document {

class Journal {
 public:
  explicit Journal(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  Status append(const nlohmann::json& record);  // returns only once the record is on disk
  Result<std::vector<nlohmann::json>> read() const;  // a torn last line (killed mid-write) is dropped
  Status clear();
  // Replaces the whole journal by one record, atomically (a kill at any moment leaves either the
  // old journal or the new one, never none).
  Status reset(const nlohmann::json& record);
  bool empty() const;

 private:
  std::string path_;
};

}  // namespace osteo::document
