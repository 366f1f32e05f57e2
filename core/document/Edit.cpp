#include "document/Edit.h"

namespace osteo::document {

nlohmann::json LabelMapEdit::record() const {
  nlohmann::json r{{"op", "label"}, {"what", what_}, {"runs", delta_.toJson()}};
  if (!from_.is_null()) r["from"] = from_;
  return r;
}

int64_t LayersEdit::bytes() const {
  // The volumes this step alone keeps alive: one side of the swap is the one shown.
  int64_t b = 0;
  if (before_.volume != after_.volume) b += int64_t(after_.volume->data.size() * sizeof(after_.volume->data[0]));
  if (before_.labels != after_.labels) b += int64_t(after_.labels->data.size());
  return b;
}

std::unique_ptr<Edit> cropEdit(const Layers& now, const image::Box& box, nlohmann::json record) {
  Layers after{std::make_shared<const image::ScanVolume>(image::crop(*now.volume, box)),
               std::make_shared<image::LabelVolume>(image::crop(*now.labels, box))};
  return std::make_unique<LayersEdit>(now, std::move(after), std::move(record), "Crop to ROI");
}

std::unique_ptr<Edit> filterEdit(const Layers& now, std::shared_ptr<const image::ScanVolume> filtered, nlohmann::json record) {
  return std::make_unique<LayersEdit>(now, Layers{std::move(filtered), now.labels}, std::move(record), "Filter");
}

}  // namespace osteo::document
