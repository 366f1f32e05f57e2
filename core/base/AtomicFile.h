#pragma once
// Files are written through a hidden temporary sibling that is renamed into place, so a failed or
// interrupted write never leaves a partial file under the final name.
#include <functional>
#include <string>

#include "base/Result.h"

namespace osteo {

// `write` receives the temporary path (same folder, same file-name ending, so format detection by
// extension still works) and writes the whole content there.
Status writeAtomically(const std::string& path, const std::function<Status(const std::string& tmp)>& write);

Status writeTextFile(const std::string& path, const std::string& text);

}  // namespace osteo
