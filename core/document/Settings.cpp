#include "document/Settings.h"

#include "base/JsonInteger.h"
#include "base/ParamsJson.h"

namespace osteo::document {

nlohmann::json settingsToJson(const Settings& s) {
  nlohmann::json region = paramsToJson(s.region);
  region["shown"] = s.regionShown;
  nlohmann::json meshed = nlohmann::json::object();
  if (s.meshed.surface) meshed["surface"] = paramsToJson(*s.meshed.surface);
  if (s.meshed.tetgen) meshed["tetgen"] = paramsToJson(*s.meshed.tetgen);
  return {{"filters", pipeline::chainToJson(s.filters)},
          {"stretch", paramsToJson(s.stretch)},
          {"region", region},
          {"snake", paramsToJson(s.snake)},
          {"classifier", paramsToJson(s.classifier)},
          {"labels", s.labels},
          {"active_label", s.activeLabel},
          {"draw_over", {{"mode", s.drawOver.mode}, {"label", s.drawOver.only}}},
          {"surface", paramsToJson(s.surface)},
          {"tetgen", paramsToJson(s.tetgen)},
          {"export", paramsToJson(s.exports)},
          {"meshed", meshed}};
}

namespace {

// Reads `field` from j[key] when j holds it; a value that does not read leaves `field` as it was
// and adds "key: why" to `problems`.
template <class F>
void readKey(const nlohmann::json& j, const char* key, std::string& problems, F&& read) {
  if (!j.contains(key)) return;
  std::string why;
  try {
    why = read(j.at(key));
  } catch (const std::exception& e) {
    why = e.what();
  }
  if (why.empty()) return;
  problems += (problems.empty() ? "" : "; ") + std::string(key) + ": " + why;
}

template <class P>
std::string readParams(const nlohmann::json& v, P& into) {
  auto p = paramsFromJson<P>(v);
  if (!p) return p.error().message;
  into = std::move(p).value();
  return {};
}

}  // namespace

ReadSettings settingsFromJson(const nlohmann::json& j, const Settings& base) {
  ReadSettings r{base, {}};
  Settings& s = r.settings;
  if (!j.is_object()) {
    r.problems = "the settings are not a JSON object";
    return r;
  }
  std::string& problems = r.problems;
  readKey(j, "filters", problems, [&](const nlohmann::json& v) -> std::string {
    auto chain = pipeline::chainFromJson(v);
    if (!chain) return chain.error().message;
    s.filters = std::move(chain).value();
    return {};
  });
  readKey(j, "stretch", problems, [&](const nlohmann::json& v) -> std::string {
    image::StretchParams st;
    if (auto why = readParams(v, st); !why.empty()) return why;
    if (auto ok = image::validateStretch(st); !ok) return ok.error().message;
    s.stretch = st;
    return {};
  });
  readKey(j, "region", problems, [&](const nlohmann::json& v) -> std::string {
    nlohmann::json params = v;
    const bool shown = params.is_object() && params.value("shown", false);
    if (params.is_object()) params.erase("shown");
    if (auto why = readParams(params, s.region); !why.empty()) return why;
    s.regionShown = shown;
    return {};
  });
  readKey(j, "snake", problems, [&](const nlohmann::json& v) { return readParams(v, s.snake); });
  readKey(j, "classifier", problems, [&](const nlohmann::json& v) { return readParams(v, s.classifier); });
  readKey(j, "labels", problems, [&](const nlohmann::json& v) {
    s.labels = v.get<segmentation::LabelTable>();
    return std::string();
  });
  readKey(j, "active_label", problems, [&](const nlohmann::json& v) {
    s.activeLabel = jsonInteger<uint8_t>(v);
    return std::string();
  });
  readKey(j, "draw_over", problems, [&](const nlohmann::json& v) {
    s.drawOver = {v.at("mode").get<segmentation::DrawOver>(), jsonInteger<uint8_t>(v.at("label"))};
    return std::string();
  });
  readKey(j, "surface", problems, [&](const nlohmann::json& v) { return readParams(v, s.surface); });
  readKey(j, "tetgen", problems, [&](const nlohmann::json& v) { return readParams(v, s.tetgen); });
  readKey(j, "export", problems, [&](const nlohmann::json& v) { return readParams(v, s.exports); });
  readKey(j, "meshed", problems, [&](const nlohmann::json& v) -> std::string {
    if (!v.is_object()) return "not a JSON object";
    Meshed m;
    if (v.contains("surface")) {
      if (auto why = readParams(v.at("surface"), m.surface.emplace()); !why.empty()) return "surface: " + why;
      // Shown meshes made before the surface stage's version 2 had the label's voxels as they were,
      // before version 3 the label's largest piece alone: made again (and replayed) as they ran.
      if (!v.at("surface").contains("bridge_diagonals")) m.surface->upgradeFrom(1);
      else if (!v.at("surface").contains("min_piece_mm3")) m.surface->upgradeFrom(2);
    }
    if (v.contains("tetgen"))
      if (auto why = readParams(v.at("tetgen"), m.tetgen.emplace()); !why.empty()) return "tetgen: " + why;
    s.meshed = std::move(m);
    return {};
  });
  return r;
}

}  // namespace osteo::document
