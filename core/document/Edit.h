#pragma once
// The undoable changes of a document. An Edit is a value that knows its journal record, how to apply
// and revert itself on the document's layers and how much memory its undo step holds; the Document
// journals the record before it applies the edit. A label-map change holds only the runs of voxels it
// changed; a crop or a filter swaps immutable volumes, so its undo costs a pointer.
#include <cstdint>
#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "image/Crop.h"
#include "image/Volume.h"
#include "segmentation/LabelEdit.h"

namespace osteo::document {

// What the edits change: the scan as shown (after crops and filters) and the label map on its grid.
struct Layers {
  std::shared_ptr<const image::ScanVolume> volume;
  std::shared_ptr<image::LabelVolume> labels;
};

class Edit {
 public:
  virtual ~Edit() = default;
  virtual const std::string& what() const = 0;    // for the Edit menu: "Brush stroke", "Crop to ROI"
  virtual nlohmann::json record() const = 0;      // the journal record that replays it
  virtual void apply(Layers& layers) = 0;
  virtual void revert(Layers& layers) = 0;
  virtual int64_t bytes() const = 0;              // memory the undo step holds beyond the shown layers
  virtual const segmentation::LabelDelta* delta() const { return nullptr; }  // the voxels a label edit changes
};

// A label-map change: {"op": "label", "what", "runs", "from"}. `from` names the recipe stages that made
// it ({"label", "roi", "stages"}), for Save recipe and provenance; null for a hand edit.
class LabelMapEdit final : public Edit {
 public:
  LabelMapEdit(segmentation::LabelDelta delta, std::string what, nlohmann::json from = nullptr)
      : delta_(std::move(delta)), what_(std::move(what)), from_(std::move(from)) {}
  const std::string& what() const override { return what_; }
  nlohmann::json record() const override;
  void apply(Layers& l) override { delta_.apply(*l.labels); }
  void revert(Layers& l) override { delta_.revert(*l.labels); }
  int64_t bytes() const override { return delta_.bytes(); }
  const segmentation::LabelDelta* delta() const override { return &delta_; }

 private:
  segmentation::LabelDelta delta_;
  std::string what_;
  nlohmann::json from_;
};

// A crop or a filter chain: the layers before and after, swapped ({"op": "crop"} or {"op": "filter"}).
class LayersEdit final : public Edit {
 public:
  LayersEdit(Layers before, Layers after, nlohmann::json record, std::string what)
      : before_(std::move(before)), after_(std::move(after)), record_(std::move(record)), what_(std::move(what)) {}
  const std::string& what() const override { return what_; }
  nlohmann::json record() const override { return record_; }
  void apply(Layers& l) override { l = after_; }
  void revert(Layers& l) override { l = before_; }
  int64_t bytes() const override;

 private:
  Layers before_, after_;
  nlohmann::json record_;
  std::string what_;
};

// The edits a crop to `box` and a filter chain's result `filtered` make of the layers `now`, as the
// workstation performs them and a replay rebuilds them (`record`: their journal record).
std::unique_ptr<Edit> cropEdit(const Layers& now, const image::Box& box, nlohmann::json record);
std::unique_ptr<Edit> filterEdit(const Layers& now, std::shared_ptr<const image::ScanVolume> filtered, nlohmann::json record);

}  // namespace osteo::document
