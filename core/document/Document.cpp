#include "document/Document.h"

#include "document/Replay.h"

namespace osteo::document {

Document::Document(std::string journalPath) : journal_(std::move(journalPath)) {}

Status Document::write(const nlohmann::json& record) {
  if (!replaying_ && journalled())
    if (auto s = journal_.append(record); !s)
      return Error{s.error().kind, "the edit journal cannot be written (" + s.error().message +
                                       "): nothing was changed; save the project to keep the session"};
  return applyRecord(state_, record);
}

Status Document::open(std::shared_ptr<const image::ScanVolume> volume, const nlohmann::json& record) {
  Status written = ok();
  if (!record.is_null()) {
    if (auto s = applyRecord(state_, record); !s) return s;
    if (!replaying_ && journalled()) written = journal_.append(record);
  }
  auto labels = std::make_shared<image::LabelVolume>(volume->geom);
  layers_ = {std::move(volume), std::move(labels)};
  done_.clear();
  undone_.clear();
  meshes_.clear();
  return written;
}

Status Document::note(const nlohmann::json& record) { return write(record); }

Status Document::replaceVolume(std::shared_ptr<const image::ScanVolume> volume, const nlohmann::json& record) {
  if (volume->geom.dims != layers_.volume->geom.dims) return badInput("the replaced scan is not on the label map's grid");
  if (!record.is_null())
    if (auto s = write(record); !s) return s;
  layers_.volume = std::move(volume);
  return ok();
}

void Document::applied(Edit& e, bool undone, const Layers& before) {
  Change c{e, undone};
  c.layersReplaced = before.volume != layers_.volume || before.labels != layers_.labels;
  if (const auto* d = e.delta()) c.meshesBecameStale = meshes_.labelsEdited(*d);
  else if (before.labels != layers_.labels) c.meshesBecameStale = meshes_.gridReplaced();
  if (listener_) listener_(c);
}

Status Document::perform(std::unique_ptr<Edit> edit) {
  if (auto s = write(edit->record()); !s) return s;
  const Layers before = layers_;
  edit->apply(layers_);
  done_.push_back(std::move(edit));
  undone_.clear();
  applied(*done_.back(), false, before);
  return ok();
}

Status Document::performPainted(segmentation::LabelDelta painted, std::string what, nlohmann::json from) {
  if (painted.empty()) return ok();
  painted.revert(*layers_.labels);
  return perform(std::make_unique<LabelMapEdit>(std::move(painted), std::move(what), std::move(from)));
}

Status Document::undo() { return step(true); }
Status Document::redo() { return step(false); }

Status Document::step(bool undoing) {
  auto& from = undoing ? done_ : undone_;
  auto& to = undoing ? undone_ : done_;
  if (from.empty()) return badInput(undoing ? "nothing to undo" : "nothing to redo");
  if (auto s = write({{"op", undoing ? "undo" : "redo"}}); !s) return s;
  const Layers before = layers_;
  if (undoing) from.back()->revert(layers_);
  else from.back()->apply(layers_);
  to.push_back(std::move(from.back()));
  from.pop_back();
  applied(*to.back(), undoing, before);
  return ok();
}

Result<int> Document::changeSettings(const Settings& s) {
  int changed = 0;
  const nlohmann::json now = settingsToJson(s);  // items() refers to it: it must outlive the loop
  for (const auto& [key, value] : now.items()) {
    if (state_.settings.contains(key) && state_.settings.at(key) == value) continue;
    if (auto w = write({{"op", "set"}, {"key", key}, {"value", value}}); !w) {
      settings_ = settingsFromJson(state_.settings, settings_).settings;  // what was journalled
      return w.error();
    }
    ++changed;
  }
  settings_ = s;
  return changed;
}

int64_t Document::undoBytes() const {
  int64_t b = 0;
  for (const auto& e : done_) b += e->bytes();
  for (const auto& e : undone_) b += e->bytes();
  return b;
}

Result<std::unique_ptr<Edit>> Document::fromRecord(const nlohmann::json& e, const FilterResults& filters,
                                                   size_t& nextFilter) const {
  const std::string op = e.at("op").get<std::string>();
  if (op == "crop") {
    auto box = boxInGrid(e.at("box"), layers_.volume->geom);
    if (!box) return box.error();
    return cropEdit(layers_, *box, e);
  }
  if (op == "filter") {
    if (nextFilter >= filters.volumes.size()) return filters.error.value_or(badInput("a filter edit was not recomputed"));
    const auto& volume = filters.volumes[nextFilter++];
    if (volume->geom.dims != layers_.volume->geom.dims) return badInput("the filtered scan is not on the label map's grid");
    return filterEdit(layers_, volume, e);
  }
  if (op == "label") {
    auto d = segmentation::LabelDelta::fromJson(e.contains("runs") ? e.at("runs") : nlohmann::json(),
                                                layers_.labels->geom.voxelCount());
    if (!d) return d.error();
    return std::unique_ptr<Edit>(std::make_unique<LabelMapEdit>(std::move(d).value(), e.value("what", "label edit"),
                                                                e.contains("from") ? e.at("from") : nlohmann::json()));
  }
  return badInput("unknown edit '" + op + "'");
}

std::vector<nlohmann::json> replayedRecords(const ProjectState& s, bool undone) {
  std::vector<nlohmann::json> all = s.edits;
  if (undone) all.insert(all.end(), s.redo.rbegin(), s.redo.rend());
  return all;
}

Status Document::replay(const ProjectState& s, const FilterResults& filters, bool undone) {
  const std::vector<nlohmann::json> all = replayedRecords(s, undone);
  // The state grows edit by edit, so that a replay stopped early keeps exactly what was applied.
  state_ = s;
  state_.edits.clear();
  state_.redo.clear();
  replaying_ = true;
  Status result = ok();
  size_t nextFilter = 0;
  for (size_t i = 0; i < all.size() && result; ++i) {
    if (all[i].value("op", "") == "filter" && nextFilter >= filters.volumes.size() && filters.error) {
      result = *filters.error;  // named by replayFilters
      break;
    }
    Result<std::unique_ptr<Edit>> edit = badInput("");
    try {
      edit = fromRecord(all[i], filters, nextFilter);
    } catch (const std::exception& ex) {
      edit = badInput(ex.what());
    }
    if (!edit) {
      result = editError(i, all[i], edit.error().message);
      break;
    }
    result = perform(std::move(edit).value());
  }
  // With `undone`, the history ends as it was: the undone edits undone again, most recent first.
  if (result && undone)
    for (size_t i = 0; i < s.redo.size() && result; ++i) result = undo();
  replaying_ = false;
  if (result) state_ = s;
  settings_ = settingsFromJson(s.settings, settings_).settings;
  if (auto j = restartJournal(); !j && result) return j;
  return result;
}

Status Document::restartJournal() {
  if (!journalled()) return ok();
  return journal_.reset({{"op", "state"}, {"project", toJson(state_)}});
}

std::optional<Recovery> recover(const Journal& journal) {
  if (journal.empty()) return std::nullopt;
  auto read = journal.read();
  if (!read || read->records.empty()) return std::nullopt;
  Recovery r;
  if (read->damagedLine > 0)
    r.warning = "The journal is damaged at line " + std::to_string(read->damagedLine) +
                ": the edits before it can be recovered, the " + std::to_string(read->linesLost) +
                " line(s) from there on cannot.";
  for (const auto& record : read->records)
    if (auto st = applyRecord(r.state, record); !st) {  // keep what replays cleanly, and say where it stopped
      r.warning = "Replay stopped at an edit that does not apply (" + st.error().message +
                  "): the edits before it can be recovered.";
      break;
    }
  if (r.state.scan.empty()) return std::nullopt;
  return r;
}

}  // namespace osteo::document
