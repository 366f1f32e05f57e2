#include "segmentation/Forest.h"

#include <cmath>
#include <stdexcept>

#include "base/JsonInteger.h"

namespace osteo::segmentation {

void to_json(nlohmann::json& j, const Forest& f) {
  nlohmann::json trees = nlohmann::json::array();
  for (const auto& t : f.trees) {
    nlohmann::json flat = nlohmann::json::array();
    for (const auto& n : t) {
      flat.push_back(n.feature);
      flat.push_back(n.threshold);
      flat.push_back(n.left);
      flat.push_back(n.bone);
    }
    trees.push_back(std::move(flat));
  }
  if (f.spacingMm[0] > 0) j = {{"spacing_mm", f.spacingMm}, {"trees", std::move(trees)}};
  else j = std::move(trees);
}

void from_json(const nlohmann::json& j, Forest& f) {
  f.spacingMm = {0, 0, 0};
  const nlohmann::json* trees = &j;
  if (j.is_object()) {
    if (!j.contains("spacing_mm") || !j.contains("trees") || !j.at("spacing_mm").is_array() || j.at("spacing_mm").size() != 3)
      throw std::invalid_argument("a classify model holds spacing_mm (three numbers) and its trees");
    for (size_t a = 0; a < 3; ++a) {
      f.spacingMm[a] = j.at("spacing_mm")[a].get<double>();
      if (!(f.spacingMm[a] > 0 && f.spacingMm[a] < 1000)) throw std::invalid_argument("a classify model's spacing_mm lies outside (0, 1000) mm");
    }
    trees = &j.at("trees");
  }
  if (!trees->is_array()) throw std::invalid_argument("a classify model is an array of trees");
  f.trees.clear();
  for (const auto& flat : *trees) {
    if (!flat.is_array() || flat.empty() || flat.size() % 4 != 0)
      throw std::invalid_argument("a tree of the model is a flat array of nodes [feature, threshold, left, bone]");
    std::vector<ForestNode> t(flat.size() / 4);
    for (size_t n = 0; n < t.size(); ++n) {
      t[n].feature = jsonInteger<int32_t>(flat[4 * n]);
      t[n].threshold = flat[4 * n + 1].get<float>();
      t[n].left = jsonInteger<int32_t>(flat[4 * n + 2]);
      t[n].bone = flat[4 * n + 3].get<float>();
      // Children lie after their parent: a walk always ends, inside the tree.
      if (t[n].feature >= kClassifierFeatures || (t[n].feature >= 0 && (t[n].left <= int32_t(n) || size_t(t[n].left) + 1 >= t.size())))
        throw std::invalid_argument("a node of the model points outside its tree");
      if (!std::isfinite(t[n].threshold) || !(t[n].bone >= 0 && t[n].bone <= 1))
        throw std::invalid_argument("a node of the model holds a number out of range");
    }
    f.trees.push_back(std::move(t));
  }
}

}  // namespace osteo::segmentation
