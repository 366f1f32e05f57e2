#include "pipeline/Recipe.h"

#include <fstream>

#include "base/AtomicFile.h"
#include "base/JsonFormat.h"
#include "base/JsonText.h"
#include "base/ParamsJson.h"
#include "export/Provenance.h"

namespace osteo::pipeline {
namespace {

template <class P>
Result<Stage> parseAs(const nlohmann::json& j) {
  auto p = paramsFromJson<P>(j.contains("params") ? j.at("params") : nlohmann::json::object());
  if (!p) return p.error();
  // A stage written by an older version keeps that version's behaviour where a new field changed it.
  if constexpr (requires(P& q) { q.upgradeFrom(1); }) {
    const auto v = j.find("version");
    if (v != j.end() && v->is_number_integer() && v->get<int64_t>() < P::kVersion) p->upgradeFrom(int(v->get<int64_t>()));
  }
  return Stage{std::move(p).value()};
}

// Tries every alternative of the variant, in order, by stage id.
template <size_t I = 0>
Result<Stage> parseStage(const std::string& id, const nlohmann::json& j) {
  if constexpr (I == std::variant_size_v<Stage>) {
    return badInput("unknown stage '" + id + "'");
  } else {
    using P = std::variant_alternative_t<I, Stage>;
    if (id == P::kStage) return parseAs<P>(j);
    return parseStage<I + 1>(id, j);
  }
}

}  // namespace

const char* stageId(const Stage& s) {
  return std::visit([](const auto& p) { return std::decay_t<decltype(p)>::kStage; }, s);
}

bool isCleanup(const Stage& s) {
  return std::holds_alternative<segmentation::HoleFillParams>(s) || std::holds_alternative<segmentation::SolidifyParams>(s) ||
         std::holds_alternative<segmentation::EdgeTrimParams>(s) || std::holds_alternative<segmentation::JointSplitParams>(s) ||
         std::holds_alternative<segmentation::ComponentsParams>(s);
}

nlohmann::json stageToJson(const Stage& s) {
  return std::visit(
      [](const auto& p) {
        using P = std::decay_t<decltype(p)>;
        return nlohmann::json{{"stage", P::kStage}, {"version", P::kVersion}, {"params", paramsToJson(p)}};
      },
      s);
}

Result<Stage> stageFromJson(const nlohmann::json& j) {
  if (!j.is_object() || !j.contains("stage") || !j.at("stage").is_string())
    return badInput("a recipe stage needs a \"stage\" name");
  return parseStage(j.at("stage").get<std::string>(), j);
}

nlohmann::json recipeToJson(const Recipe& r) {
  nlohmann::json stages = nlohmann::json::array();
  for (const auto& s : r.stages) stages.push_back(stageToJson(s));
  nlohmann::json j = {{"format", "osteomesh-recipe"}, {"version", 1},     {"scan", r.scan},     {"labels", r.labels},
          {"series_uid", r.seriesUid},    {"output", r.output}, {"label", r.label},   {"stages", stages}};
  if (!r.labelTable.labels.empty()) j["label_table"] = r.labelTable;
  return j;
}

Result<Recipe> recipeFromJson(const nlohmann::json& j) {
  if (!isFormat(j, "osteomesh-recipe"))
    return badInput("not an OsteoMesh recipe (\"format\": \"osteomesh-recipe\" missing)");
  Recipe r;
  try {
    r.scan = j.value("scan", "");
    r.labels = j.value("labels", "");
    r.seriesUid = j.value("series_uid", "");
    r.output = j.value("output", "");
    if (j.contains("label")) j.at("label").get_to(r.label);
    if (j.contains("label_table")) j.at("label_table").get_to(r.labelTable);
  } catch (const std::exception& e) {
    return badInput(std::string("recipe: ") + e.what());
  }
  if (j.contains("stages")) {
    if (!j.at("stages").is_array()) return badInput("recipe: \"stages\" must be a list");
    for (const auto& s : j.at("stages")) {
      auto st = stageFromJson(s);
      if (!st) return st.error();
      r.stages.push_back(std::move(st).value());
    }
  }
  return r;
}

Status setParameter(Recipe& r, const std::string& assignment) {
  const size_t dot = assignment.find('.'), eq = assignment.find('=');
  if (dot == std::string::npos || eq == std::string::npos || dot == 0 || eq < dot + 2)
    return badInput("--set " + assignment + ": expected STAGE.FIELD=VALUE (for example aniso.iterations=10)");
  const std::string id = assignment.substr(0, dot), field = assignment.substr(dot + 1, eq - dot - 1),
                    text = assignment.substr(eq + 1);
  auto value = nlohmann::json::parse(text, nullptr, false);
  if (value.is_discarded()) value = text;
  std::string present;
  for (Stage& s : r.stages) {
    if (id != stageId(s)) {
      present += std::string(present.empty() ? "" : ", ") + stageId(s);
      continue;
    }
    return std::visit(
        [&](auto& p) -> Status {
          auto set = paramsFromJson(nlohmann::json{{field, value}}, p);
          if (!set) return badInput("--set " + assignment + ": " + set.error().message);
          p = std::move(set).value();
          return ok();
        },
        s);
  }
  return badInput("--set " + assignment + ": the recipe has no " + id + " stage (it has: " + present +
                  "; osteomesh-cli stages lists every stage)");
}

Result<Recipe> loadRecipe(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return badInput("cannot open recipe " + path);
  // A recipe file, or a file OsteoMesh exported (a deck, a mesh): the recipe in its provenance.
  in >> std::ws;
  const bool json = in.peek() == '{';
  std::string text;
  if (!json) {
    auto found = exporter::recipeFromProvenance(in);
    if (!found) return badInput(path + " is neither a recipe (JSON) nor a file exported with its recipe");
    text = std::move(*found);
  }
  nlohmann::json j;
  try {
    j = json ? nlohmann::json::parse(in) : nlohmann::json::parse(text);
  } catch (const std::exception& e) {
    return badInput((json ? "recipe " : "the recipe in the provenance of ") + path + " is not valid JSON: " + e.what());
  }
  return recipeFromJson(j);
}

std::string recipeText(const Recipe& r) { return jsonText(recipeToJson(r), 2) + "\n"; }

Status saveRecipe(const Recipe& r, const std::string& path) { return writeTextFile(path, recipeText(r)); }

}  // namespace osteo::pipeline
