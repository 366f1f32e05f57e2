#pragma once
// A fresh temporary folder removed with its content when the test ends.
#include <filesystem>
#include <string>

namespace osteo::test {

class TempDir {
 public:
  TempDir();
  ~TempDir();
  const std::filesystem::path& path() const { return path_; }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

// Runs a shell command, returning its exit status and what it wrote to stdout and stderr.
struct CommandResult {
  int status = -1;
  std::string out, err;
};
CommandResult runCommand(const std::string& command);

// Runs osteomesh-cli (OSTEO_CLI, defined by the test targets) with `args`.
inline CommandResult cli(const std::string& args) { return runCommand(std::string(OSTEO_CLI) + " " + args); }

}  // namespace osteo::test
