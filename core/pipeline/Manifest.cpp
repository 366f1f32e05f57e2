#include "pipeline/Manifest.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "base/Numbers.h"

namespace osteo::pipeline {
namespace {

namespace fs = std::filesystem;

// The fields of the record starting at `at`; `at` moves past it. Quoted fields may hold commas,
// doubled quotes and line breaks.
Result<std::vector<std::string>> record(const std::string& text, size_t& at, int& line) {
  std::vector<std::string> fields(1);
  bool quoted = false, wasQuoted = false;
  const int first = line;
  for (; at < text.size(); ++at) {
    const char c = text[at];
    if (quoted) {
      if (c == '"' && at + 1 < text.size() && text[at + 1] == '"') {
        fields.back() += '"';
        ++at;
      } else if (c == '"') {
        quoted = false;
      } else {
        if (c == '\n') ++line;
        fields.back() += c;
      }
    } else if (c == '"') {
      if (wasQuoted || !fields.back().empty()) return badInput("manifest line " + std::to_string(line) + ": a quote inside an unquoted field");
      quoted = wasQuoted = true;
    } else if (c == ',') {
      fields.emplace_back();
      wasQuoted = false;
    } else if (c == '\n' || c == '\r') {
      if (c == '\r' && at + 1 < text.size() && text[at + 1] == '\n') ++at;
      ++at;
      ++line;
      return fields;
    } else {
      if (wasQuoted) return badInput("manifest line " + std::to_string(line) + ": text after a closing quote");
      fields.back() += c;
    }
  }
  if (quoted) return badInput("manifest line " + std::to_string(first) + ": a quoted field is not closed");
  ++line;
  return fields;
}

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t"), e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

bool safeId(const std::string& id) {
  return !id.empty() && id != "." && id != ".." && id.size() <= 128 &&
         std::all_of(id.begin(), id.end(), [](char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '.' || c == '_' || c == '-'; });
}

std::string resolved(const std::string& path, const std::string& folder) {
  if (path.empty() || fs::path(path).is_absolute() || folder.empty()) return path;
  return (fs::path(folder) / path).lexically_normal().string();
}

}  // namespace

Result<std::vector<ManifestRow>> parseManifest(const std::string& text, const std::string& folder) {
  size_t at = 0;
  int line = 1;
  if (text.compare(0, 3, "\xEF\xBB\xBF") == 0) at = 3;  // a spreadsheet's byte-order mark
  auto header = record(text, at, line);
  if (!header) return header.error();
  std::vector<std::string> columns;
  for (const auto& h : *header) columns.push_back(trimmed(h));
  auto column = [&](const std::string& name) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    return it == columns.end() ? -1 : int(it - columns.begin());
  };
  if (column("id") < 0 || column("scan") < 0) return badInput("manifest line 1: the header must name the columns id and scan");
  const std::set<std::string> known{"id", "scan", "series", "truth", "truth_label"};
  for (size_t c = 0; c < columns.size(); ++c) {
    if (std::count(columns.begin(), columns.end(), columns[c]) > 1) return badInput("manifest line 1: column " + columns[c] + " is named twice");
    if (!known.count(columns[c]) && columns[c].find('.') == std::string::npos)
      return badInput("manifest line 1: unknown column '" + columns[c] + "' (id, scan, series, truth, truth_label or STAGE.FIELD)");
  }
  std::vector<ManifestRow> rows;
  std::set<std::string> ids;
  while (at < text.size()) {
    const int here = line;
    auto fields = record(text, at, line);
    if (!fields) return fields.error();
    if (fields->size() == 1 && trimmed((*fields)[0]).empty()) continue;  // a blank line
    const std::string where = "manifest line " + std::to_string(here) + ": ";
    if (fields->size() != columns.size())
      return badInput(where + std::to_string(fields->size()) + " fields, the header has " + std::to_string(columns.size()));
    ManifestRow r;
    r.line = here;
    for (size_t c = 0; c < columns.size(); ++c) {
      const std::string v = columns[c].find('.') == std::string::npos ? trimmed((*fields)[c]) : (*fields)[c];
      if (columns[c] == "id") r.id = v;
      else if (columns[c] == "scan") r.scan = resolved(v, folder);
      else if (columns[c] == "series") r.series = v;
      else if (columns[c] == "truth") r.truth = resolved(v, folder);
      else if (columns[c] == "truth_label") {
        if (v.empty()) continue;
        auto n = parseNumber(v, "truth_label", 1, 255);
        if (!n || *n != double(int(*n))) return badInput(where + "truth_label must be a label value 1..255");
        r.truthLabel = int(*n);
      } else if (!trimmed(v).empty()) {
        r.sets.push_back(columns[c] + "=" + v);
      }
    }
    if (!safeId(r.id)) return badInput(where + "the id '" + r.id + "' is not a folder name (letters, digits, '.', '_', '-')");
    if (!ids.insert(r.id).second) return badInput(where + "the id " + r.id + " is given twice");
    if (r.scan.empty()) return badInput(where + "no scan given");
    rows.push_back(std::move(r));
  }
  if (rows.empty()) return badInput("the manifest lists no scan");
  return rows;
}

Result<std::vector<ManifestRow>> readManifest(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return ioError("cannot read the manifest " + path);
  std::ostringstream text;
  text << in.rdbuf();
  if (text.str().size() > (64u << 20)) return badInput("the manifest " + path + " is larger than 64 MB");
  return parseManifest(text.str(), fs::absolute(path).parent_path().string());
}

std::string csvField(const std::string& value) {
  if (value.find_first_of(",\"\n\r") == std::string::npos) return value;
  std::string out = "\"";
  for (char c : value) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

}  // namespace osteo::pipeline
