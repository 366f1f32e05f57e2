#pragma once
// The edit journal: one JSON record per line, appended and flushed to disk (fsync) *before* the edit
// is applied, so that a killed process leaves every edit it made on disk.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"

namespace osteo::document {

struct JournalContents {
  std::vector<nlohmann::json> records;  // the whole records up to the first damaged one
  int64_t damagedLine = 0;              // 1-based line that is not a record (0: none), not the torn last one
  int64_t linesLost = 0;                // lines from the damaged one on, not replayed
};

class Journal {
 public:
  explicit Journal(std::string path) : path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  Status append(const nlohmann::json& record);  // returns only once the record is on disk
  // A torn last line (a kill mid-write: no newline after it) is dropped; a damaged line elsewhere
  // ends the records there and is reported, so the user can keep what precedes it.
  Result<JournalContents> read() const;
  Status clear();
  // Replaces the whole journal by one record, atomically (a kill at any moment leaves either the
  // old journal or the new one, never none).
  Status reset(const nlohmann::json& record);
  bool empty() const;

 private:
  std::string path_;
};

}  // namespace osteo::document
