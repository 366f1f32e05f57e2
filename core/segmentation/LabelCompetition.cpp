#include "segmentation/LabelCompetition.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <limits>
#include <thread>

#include "segmentation/LabelTable.h"


namespace osteo::segmentation {
namespace {
// A front's code in the owner map: its index + 1 (0 is no front, kSeveral two or more).
constexpr uint8_t kSeveral = OwnerMap::kSeveral;
uint8_t codeOf(size_t front) { return uint8_t(front + 1); }
}  // namespace

Result<std::unique_ptr<LabelCompetition>> LabelCompetition::create(SpeedSource speed, const SnakeParams& p,
                                                                   const Index3& shift, uint8_t label) {
  if (label == 0) return badInput("region_competition: the output label must be 1..255");
  if (p.bubbles.empty()) return badInput("region_competition: place at least one bubble");
  if (const auto* r = std::get_if<ScanRegion>(&speed))
    if (auto s = image::checkBox(r->box, r->scan->geom); !s) return s.error();
  std::unique_ptr<LabelCompetition> lc(new LabelCompetition);
  for (const Bubble& b : p.bubbles) lc->values_.push_back(b.label ? b.label : label);
  std::sort(lc->values_.begin(), lc->values_.end());
  lc->values_.erase(std::unique(lc->values_.begin(), lc->values_.end()), lc->values_.end());
  if (lc->values_.size() >= kSeveral) return badInput("region_competition: at most 254 labels compete in one run");
  // One map of the forces for all fronts (the same weights: only their bubbles differ).
  const auto forces = std::make_shared<const SpeedField>(std::move(speed), p);
  for (size_t n = 0; n < lc->values_.size(); ++n) {
    SnakeParams one = p;
    one.bubbles.clear();
    for (const Bubble& b : p.bubbles)
      if ((b.label ? b.label : label) == lc->values_[n]) one.bubbles.push_back(b);
    auto rc = RegionCompetition::create(forces, one, shift);
    if (!rc) return rc.error();
    lc->fronts_.push_back(std::move(rc).value());
  }
  lc->offBone_ = segmentation::bubblesOffBone(*forces, p.bubbles, shift);  // each inside the grid (create checked)
  if (lc->fronts_.size() > 1) {
    lc->owners_ = std::make_unique<OwnerMap>(forces->grid().dims);
    for (size_t f = 0; f < lc->fronts_.size(); ++f) {
      lc->fronts_[f]->recordFlips();
      lc->fronts_[f]->setOwners(lc->owners_.get(), codeOf(f));
    }
  }
  return lc;
}

SnakeStatus LabelCompetition::status() const {
  SnakeStatus s;
  s.converged = true;
  for (const auto& f : fronts_) {
    const SnakeStatus& o = f->status();
    s.iterations = std::max(s.iterations, o.iterations);
    s.rmsChange = std::max(s.rmsChange, o.rmsChange);
    s.movedVoxels += o.movedVoxels;
    s.converged = s.converged && o.converged;
  }
  return s;
}

Result<SnakeStatus> LabelCompetition::run(int iterations, TaskContext& ctx, const Hook& hook) {
  if (fronts_.size() == 1) {
    RegionCompetition& rc = *fronts_.front();
    auto r = rc.run(iterations, ctx, hook ? RegionCompetition::IterationHook([&](int done, double rms) {
      SnakeStatus running = rc.status();
      running.iterations = done;
      running.rmsChange = rms;
      return hook(running, [&] { return labelsAround(); });
    }) : RegionCompetition::IterationHook());
    return r ? Result<SnakeStatus>(status()) : Result<SnakeStatus>(r.error());
  }
  // Each front evolves in a thread of its own, in one solver run (restarting ITK's sparse field every
  // few iterations stalls small seeds: it re-initialises the front and loses its sub-voxel motion).
  // Every kRound iterations all fronts meet; there, with all of them waiting, the barriers are renewed
  // from where each front is then. What each front does between meetings depends only on the state at
  // the last one, so the result is the same whatever the threads' timing. Meetings fall on multiples
  // of kRound counted from the session's start, not this run's, so Step 30 then Step 45 gives the
  // contour one run of 75 gives (a recipe replays the session as one run).
  const size_t count = fronts_.size();
  std::vector<double> rms(count, 0);
  std::vector<char> alive(count, 1);
  std::atomic<bool> stop{false};
  std::atomic<int> meetingAt{0};  // the session's iteration of the meeting the fronts arrive at
  const int start = status().iterations;
  // At a meeting every running front waits in its hook, so each gives where it is then (a stopped
  // one, converged, where it stopped).
  auto meet = [&]() noexcept {
    try {
      renewBarriers(alive);
      SnakeStatus now = status();
      now.iterations = meetingAt;
      now.rmsChange = *std::max_element(rms.begin(), rms.end());
      if (hook && !hook(now, [&] { return labelsAround(); })) stop = true;
    } catch (...) {
      stop = true;  // a hook that throws pauses the run rather than ending the process
    }
  };
  if (start % kRound == 0) renewBarriers(alive);  // else the last meeting's barriers hold
  std::barrier sync(std::ptrdiff_t(count), meet);
  std::vector<Result<SnakeStatus>> results(count, Result<SnakeStatus>(SnakeStatus{}));
  {
    std::vector<std::jthread> threads;
    for (size_t f = 0; f < count; ++f)
      threads.emplace_back([&, f] {
        results[f] = fronts_[f]->run(iterations, ctx, [&, f](int done, double change) {
          rms[f] = change;
          if (done % kRound == 0 && done - start < iterations) {
            meetingAt = done;
            sync.arrive_and_wait();
          }
          return !stop.load();
        });
        alive[f] = 0;
        sync.arrive_and_drop();
      });
  }
  for (const auto& r : results)
    if (!r) return r.error();
  return status();
}

void LabelCompetition::renewBarriers(const std::vector<char>& alive) {
  // Since the last meeting an owner can have changed only where a front crossed a voxel: there
  // alone it is renewed, when every front can say where it did (the whole grid is a pass per
  // front, most of an iteration of a large run).
  std::vector<int64_t> changed;
  bool incremental = barriersValid_;
  for (auto& f : fronts_)
    if (auto flips = f->takeFlips()) changed.insert(changed.end(), flips->begin(), flips->end());
    else incremental = false;
  barriersValid_ = true;
  if (incremental) {
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    const Index3& d = fronts_.front()->grid().dims;
    for (int64_t v : changed) {
      uint8_t code = 0;
      for (size_t f = 0; f < fronts_.size(); ++f)
        if (fronts_[f]->value(v) <= 0) code = OwnerMap::claimed(code, codeOf(f));
      owners_->set(v % d[0], (v / d[0]) % d[1], v / (d[0] * d[1]), code);
    }
  } else {
    owners_->clear();
    for (size_t f = 0; f < fronts_.size(); ++f) fronts_[f]->addClaims(*owners_, codeOf(f));
  }
  for (size_t f = 0; f < fronts_.size(); ++f)
    if (alive[f]) fronts_[f]->ownersChanged(incremental ? &changed : nullptr);
}

void LabelCompetition::rewind() {
  barriersValid_ = false;  // the next run starts by renewing them everywhere
  for (auto& f : fronts_) f->rewind();
}

image::LabelVolume LabelCompetition::labels() const {
  const Index3 d = fronts_.front()->grid().dims;
  return labelsOn({{0, 0, 0}, {d[0] - 1, d[1] - 1, d[2] - 1}});
}

LabelCompetition::Around LabelCompetition::labelsAround() const {
  image::Box box = fronts_.front()->extent();
  for (size_t f = 1; f < fronts_.size(); ++f) {
    const image::Box e = fronts_[f]->extent();
    box.include(e.lo, e.hi);
  }
  if (box.holdsNothing()) box = {};  // no bone: one voxel
  return {labelsOn(box), box.lo};
}

image::LabelVolume LabelCompetition::labelsOn(const image::Box& box) const {
  image::LabelVolume out(image::cropGeometry(fronts_.front()->grid(), box));
  for (size_t f = 0; f < fronts_.size(); ++f) fronts_[f]->addClaims(out, box.lo, codeOf(f));
  // A voxel two fronts claim goes to the one it lies deeper inside.
  contested_ = 0;
  const Geometry& g = fronts_.front()->grid();
  const Index3 d = out.geom.dims;
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i) {
        uint8_t& o = out.at(i, j, k);
        if (o == kSeveral) {
          ++contested_;
          const int64_t v = g.offset(i + box.lo[0], j + box.lo[1], k + box.lo[2]);
          float deepest = std::numeric_limits<float>::max();
          for (size_t f = 0; f < fronts_.size(); ++f)
            if (const float phi = fronts_[f]->value(v); phi <= 0 && phi < deepest) {
              deepest = phi;
              o = codeOf(f);
            }
        }
        if (o) o = values_[o - 1];
      }
  return out;
}

std::vector<uint8_t> labelsGrownNothing(const image::LabelVolume& grown, const std::vector<Bubble>& bubbles,
                                        const std::vector<size_t>& offBone, uint8_t defaultLabel) {
  const std::vector<uint8_t> present = labelsIn(grown);
  std::vector<uint8_t> out;
  for (size_t b = 0; b < bubbles.size(); ++b) {
    const uint8_t l = bubbles[b].label ? bubbles[b].label : defaultLabel;
    if (std::find(offBone.begin(), offBone.end(), b) == offBone.end() &&
        !std::binary_search(present.begin(), present.end(), l) && std::find(out.begin(), out.end(), l) == out.end())
      out.push_back(l);
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace osteo::segmentation
