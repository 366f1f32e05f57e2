#pragma once
// The workstation's document without a display: the layers (scan and label map), the project state
// that saving and recovery rebuild it from, the undo history of Edits, and which derived meshes have
// gone stale. Every change goes through here and is journalled before it is applied: an edit that
// cannot be journalled is refused, so the journal never lags behind what the user sees. The
// workstation's undo stack and its views follow the Document through its listener; the headless
// replay (Replay.h) and the tests drive the same class.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "base/Result.h"
#include "document/DerivedMeshes.h"
#include "document/Edit.h"
#include "document/Journal.h"
#include "document/Project.h"
#include "document/Settings.h"

namespace osteo::document {

struct FilterResults;

// What the listener is told after an edit was applied (undone: reverted).
struct Change {
  const Edit& edit;
  bool undone = false;
  bool layersReplaced = false;     // the volume or the label map is another object (a crop, a filter)
  bool meshesBecameStale = false;  // the derived meshes were fresh and no longer show the label map
};

class Document {
 public:
  explicit Document(std::string journalPath = {});  // no path: nothing journalled (a headless replay)
  void setListener(std::function<void(const Change&)> listener) { listener_ = std::move(listener); }

  // A scan opened: an empty label map on its grid, no history, no meshes. `record` ({"op": "open"})
  // is journalled first unless it is null (a replay reopening the project's scan). The scan opens
  // even if the journal cannot be written (it is on disk already); the error says recovery is off.
  Status open(std::shared_ptr<const image::ScanVolume> volume, const nlohmann::json& record);
  // A record that is not an undoable edit (ROI, window/level, a panel's parameters): journalled,
  // then kept in the state.
  Status note(const nlohmann::json& record);
  // The scan replaced without undo (defective slices interpolated): journalled as `record` first
  // unless it is null (replayed).
  Status replaceVolume(std::shared_ptr<const image::ScanVolume> volume, const nlohmann::json& record);

  Status perform(std::unique_ptr<Edit> edit);
  // A stroke painted into the label map as a live preview: taken back, then performed, so that it too
  // is journalled before it is applied. Refused (an unwritable journal), the preview stays taken back.
  Status performPainted(segmentation::LabelDelta painted, std::string what, nlohmann::json from = nullptr);
  Status undo();
  Status redo();
  bool canUndo() const { return !done_.empty(); }
  bool canRedo() const { return !undone_.empty(); }
  const std::vector<std::unique_ptr<Edit>>& done() const { return done_; }      // oldest first
  const std::vector<std::unique_ptr<Edit>>& undone() const { return undone_; }  // most recently undone last
  int64_t undoBytes() const;

  // Rebuilds `s` on the scan just opened (its replaced slices already in): every edit in order, the
  // filters' results taken from `filters` (replayFilters, off the GUI thread), then, with `undone`,
  // the undone edits redone and undone again so the history is as it was. Nothing is journalled; the
  // journal then restarts from `s`. An edit that does not apply stops the replay and is named
  // ("edit 3 (crop) does not apply: ..."); the edits before it stay applied. The settings become
  // the project's (settingsFromJson; a key that does not read keeps its value).
  Status replay(const ProjectState& s, const FilterResults& filters, bool undone);
  // The journal restarted from the current state (after a save or an autosave: recovery replays
  // what came after), or emptied (a clean end: nothing to recover).
  Status restartJournal();
  Status clearJournal() { return journal_.clear(); }

  // The document's parameters (label table, thresholds, filter chain, bubbles, mesh settings): the
  // panels show them and ask for changes. A change is journalled, one "set" record per key that
  // changed, before it is kept; refused, the settings stay as journalled. Kept when another scan
  // opens; a replay takes the project's (keys it does not hold keep their values). Returns how many
  // keys changed.
  const Settings& settings() const { return settings_; }
  Result<int> changeSettings(const Settings& s);

  const ProjectState& state() const { return state_; }
  const Layers& layers() const { return layers_; }
  const std::shared_ptr<const image::ScanVolume>& volume() const { return layers_.volume; }
  const std::shared_ptr<image::LabelVolume>& labels() const { return layers_.labels; }
  DerivedMeshes& meshes() { return meshes_; }
  const DerivedMeshes& meshes() const { return meshes_; }
  const Journal& journal() const { return journal_; }
  bool journalled() const { return !journal_.path().empty(); }

 private:
  Status write(const nlohmann::json& record);  // journal (unless replaying), then the state
  Status step(bool undoing);                   // undo or redo the newest edit of its list
  void applied(Edit& e, bool undone, const Layers& before);
  Result<std::unique_ptr<Edit>> fromRecord(const nlohmann::json& record, const FilterResults& filters, size_t& nextFilter) const;

  Journal journal_;
  ProjectState state_;
  Settings settings_;
  Layers layers_;
  std::vector<std::unique_ptr<Edit>> done_, undone_;
  DerivedMeshes meshes_;
  std::function<void(const Change&)> listener_;
  bool replaying_ = false;
};

// The records a replay applies for `s`: its edits, then its undone ones most recent first.
std::vector<nlohmann::json> replayedRecords(const ProjectState& s, bool undone);

// The state a killed session left in its journal, if it names a scan, and why it is partial (a damaged
// line, a record that does not apply), if it is.
struct Recovery {
  ProjectState state;
  std::string warning;
};
std::optional<Recovery> recover(const Journal& journal);

}  // namespace osteo::document
