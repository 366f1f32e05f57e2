#pragma once
// Files are written through a hidden temporary sibling that is renamed into place, so a failed or
// interrupted write never leaves a partial file under the final name.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "base/Result.h"

namespace osteo {

// `write` receives the temporary path (same folder, same file-name ending, so format detection by
// extension still works) and writes the whole content there.
Status writeAtomically(const std::string& path, const std::function<Status(const std::string& tmp)>& write);

Status writeTextFile(const std::string& path, const std::string& text);

// Files that appear together or not at all (an export's formats, a label map, its sidecar and report):
// each is written under a temporary sibling name; commit() renames them all into place once every
// one was written, so a failed run changes no existing file. A set never committed removes its
// temporaries.
class FileSet {
 public:
  FileSet() = default;
  FileSet(const FileSet&) = delete;
  FileSet& operator=(const FileSet&) = delete;
  ~FileSet();
  // The temporary path to write `path` to (same folder, same ending); its folder must exist.
  Result<std::string> stage(const std::string& path);
  // Stages `path` and writes `text` to its temporary.
  Status stageText(const std::string& path, const std::string& text);
  // Creates `folder` (and missing parents) for the set; a set never committed removes them again.
  Status makeFolder(const std::string& folder);
  Status commit();

 private:
  std::vector<std::pair<std::string, std::string>> files_;  // temporary, final
  std::vector<std::string> folders_;                        // made by the set, parents first
  bool committed_ = false;
};

}  // namespace osteo
