// An edit journal's bytes: read as the recovery reads it, every record replayed into a project
// state; and the same bytes as a project file's JSON.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <string>

#include "document/Journal.h"
#include "document/Project.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string path = "/tmp/osteomesh-fuzz-journal-" + std::to_string(getpid()) + ".jsonl";
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::ofstream(path, std::ios::binary) << text;
  auto read = osteo::document::Journal(path).read();
  if (read) {
    osteo::document::ProjectState s;
    for (const auto& r : read->records)
      if (!osteo::document::applyRecord(s, r)) break;
    (void)osteo::document::toJson(s);
  }
  unlink(path.c_str());
  const auto j = nlohmann::json::parse(text, nullptr, false);
  if (!j.is_discarded()) (void)osteo::document::projectFromJson(j);
  return 0;
}
