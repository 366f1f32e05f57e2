#include "io/DicomParser.h"

#include <cstring>
#include <fstream>
#include <sstream>

namespace osteo::io {
namespace {

constexpr uint32_t kUndefined = 0xffffffffu;
constexpr DicomTag kItem = dicomTag(0xfffe, 0xe000), kItemEnd = dicomTag(0xfffe, 0xe00d),
                   kSequenceEnd = dicomTag(0xfffe, 0xe0dd), kPixelData = dicomTag(0x7fe0, 0x0010),
                   kTransferSyntax = dicomTag(0x0002, 0x0010);

std::string hexTag(DicomTag t) {
  char b[16];
  std::snprintf(b, sizeof b, "(%04X,%04X)", t >> 16, t & 0xffff);
  return b;
}

bool longLengthVr(const char* vr) {
  static const char* kLong[] = {"OB", "OD", "OF", "OL", "OV", "OW", "SQ", "SV", "UC", "UN", "UR", "UT", "UV"};
  for (const char* v : kLong)
    if (vr[0] == v[0] && vr[1] == v[1]) return true;
  return false;
}

struct Cursor {
  const std::vector<char>& b;
  const std::string& name;
  int64_t pos = 0;
  bool explicitVr = true;

  int64_t left() const { return int64_t(b.size()) - pos; }
  uint16_t u16(int64_t at) const {
    uint16_t v;
    std::memcpy(&v, b.data() + at, 2);
    return v;
  }
  uint32_t u32(int64_t at) const {
    uint32_t v;
    std::memcpy(&v, b.data() + at, 4);
    return v;
  }
  Error truncated(DicomTag t) const {
    return badInput(name + " is truncated or corrupt at element " + hexTag(t) + " (offset " + std::to_string(pos) + ")");
  }
};

struct Element {
  DicomTag tag = 0;
  std::string vr;
  uint32_t length = 0;
  int64_t valueOffset = 0;
};

Result<Element> readElement(Cursor& c, bool explicitVr) {
  if (c.left() < 8) return c.truncated(0);
  Element e;
  e.tag = dicomTag(c.u16(c.pos), c.u16(c.pos + 2));
  const bool delimiter = (e.tag >> 16) == 0xfffe;  // items and delimiters never carry a VR
  if (explicitVr && !delimiter) {
    const char* vr = c.b.data() + c.pos + 4;
    if (!std::isupper(static_cast<unsigned char>(vr[0])) || !std::isupper(static_cast<unsigned char>(vr[1])))
      return c.truncated(e.tag);
    e.vr.assign(vr, 2);
    if (longLengthVr(vr)) {
      if (c.left() < 12) return c.truncated(e.tag);
      e.length = c.u32(c.pos + 8);
      c.pos += 12;
    } else {
      e.length = c.u16(c.pos + 6);
      c.pos += 8;
    }
  } else {
    e.length = c.u32(c.pos + 4);
    c.pos += 8;
  }
  e.valueOffset = c.pos;
  if (e.length != kUndefined && int64_t(e.length) > c.left()) return c.truncated(e.tag);
  return e;
}

Status skipUndefined(Cursor& c, bool explicitVr, int depth);

// Walks the items of a sequence (or the fragments of encapsulated pixel data) up to its delimiter.
Status skipItems(Cursor& c, bool explicitVr, int depth) {
  if (depth > 32) return badInput(c.name + ": sequences nested too deeply");
  while (true) {
    auto item = readElement(c, false);
    if (!item) return item.error();
    if (item->tag == kSequenceEnd) return ok();
    if (item->tag != kItem) return c.truncated(item->tag);
    if (item->length == kUndefined) {
      if (auto s = skipUndefined(c, explicitVr, depth + 1); !s) return s;
    } else {
      c.pos += item->length;
    }
  }
}

// Walks the elements of an item of undefined length up to its item delimiter.
Status skipUndefined(Cursor& c, bool explicitVr, int depth) {
  while (true) {
    auto e = readElement(c, explicitVr);
    if (!e) return e.error();
    if (e->tag == kItemEnd) return ok();
    if (e->length == kUndefined) {
      if (auto s = skipItems(c, explicitVr, depth + 1); !s) return s;
    } else {
      c.pos += e->length;
    }
  }
}

std::string trimmed(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\0')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\0')) --e;
  return s.substr(b, e - b);
}

}  // namespace

std::string DicomHeader::text(DicomTag t) const {
  auto it = values.find(t);
  return it == values.end() ? std::string() : trimmed(it->second);
}

std::vector<double> DicomHeader::numbers(DicomTag t) const {
  std::vector<double> out;
  std::stringstream in(text(t));
  std::string item;
  while (std::getline(in, item, '\\')) {
    try {
      out.push_back(std::stod(item));
    } catch (...) {
      return {};
    }
  }
  return out;
}

double DicomHeader::number(DicomTag t, double fallback) const {
  auto v = numbers(t);
  return v.empty() ? fallback : v[0];
}

int DicomHeader::unsignedShort(DicomTag t, int fallback) const {
  auto it = values.find(t);
  if (it == values.end() || it->second.size() < 2) return fallback;
  uint16_t v;
  std::memcpy(&v, it->second.data(), 2);
  return v;
}

bool DicomHeader::nativePixels() const {
  return !encapsulated && (transferSyntax == "1.2.840.10008.1.2" || transferSyntax == "1.2.840.10008.1.2.1");
}

Status readFileBytes(const std::string& path, std::vector<char>& bytes) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) return ioError("cannot open " + path);
  const std::streamsize n = in.tellg();
  bytes.resize(size_t(std::max<std::streamsize>(n, 0)));
  in.seekg(0);
  if (!in.read(bytes.data(), n)) return ioError("cannot read " + path);
  return ok();
}

Result<DicomHeader> parseDicom(const std::vector<char>& bytes, const std::string& name) {
  if (bytes.size() < 132 || std::memcmp(bytes.data() + 128, "DICM", 4) != 0)
    return badInput(name + " is not a DICOM file (no DICM preamble)");
  DicomHeader h;
  h.fileSize = int64_t(bytes.size());
  Cursor c{bytes, name, 132};
  // File meta information: always explicit VR little endian.
  while (c.left() >= 8 && c.u16(c.pos) == 0x0002) {
    auto e = readElement(c, true);
    if (!e) return e.error();
    if (e->length == kUndefined) return c.truncated(e->tag);
    if (e->tag == kTransferSyntax) h.transferSyntax = trimmed(std::string(bytes.data() + e->valueOffset, e->length));
    c.pos += e->length;
  }
  if (h.transferSyntax.empty()) return badInput(name + " has no transfer syntax in its file meta information");
  if (h.transferSyntax == "1.2.840.10008.1.2.1.99") return badInput(name + ": deflated DICOM is not supported");
  if (h.transferSyntax == "1.2.840.10008.1.2.2") return badInput(name + ": big-endian DICOM is not supported");
  const bool explicitVr = h.transferSyntax != "1.2.840.10008.1.2";
  while (c.left() > 0) {
    auto e = readElement(c, explicitVr);
    if (!e) return e.error();
    if (e->tag == kPixelData) {
      h.hasPixelData = true;
      if (e->length == kUndefined) {
        h.encapsulated = true;
        h.pixelOffset = c.pos;
        if (auto s = skipItems(c, explicitVr, 0); !s) return s.error();
        h.pixelLength = c.pos - h.pixelOffset;
        continue;
      }
      h.pixelOffset = e->valueOffset;
      h.pixelLength = e->length;
      c.pos += e->length;
      continue;
    }
    if (e->length == kUndefined) {
      if (auto s = skipItems(c, explicitVr, 0); !s) return s.error();
      continue;
    }
    if (e->length <= 1024) h.values[e->tag] = std::string(bytes.data() + e->valueOffset, e->length);
    c.pos += e->length;
  }
  return h;
}

}  // namespace osteo::io
