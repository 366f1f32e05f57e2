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

}  // namespace osteo::document
