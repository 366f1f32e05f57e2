#include "segmentation/LabelCompetition.h"

#include <algorithm>
#include <atomic>
#include <barrier>
#include <limits>
#include <thread>

namespace osteo::segmentation {

Result<std::unique_ptr<LabelCompetition>> LabelCompetition::create(image::FloatVolume speed, const SnakeParams& p,
                                                                   const Index3& shift, uint8_t label) {
  if (label == 0) return badInput("region_competition: the output label must be 1..255");
  if (p.bubbles.empty()) return badInput("region_competition: place at least one bubble");
  std::unique_ptr<LabelCompetition> lc(new LabelCompetition);
  for (const Bubble& b : p.bubbles) lc->values_.push_back(b.label ? b.label : label);
  std::sort(lc->values_.begin(), lc->values_.end());
  lc->values_.erase(std::unique(lc->values_.begin(), lc->values_.end()), lc->values_.end());
  for (size_t n = 0; n < lc->values_.size(); ++n) {
    SnakeParams one = p;
    one.bubbles.clear();
    for (const Bubble& b : p.bubbles)
      if ((b.label ? b.label : label) == lc->values_[n]) one.bubbles.push_back(b);
    // the last front takes the map itself; the others a copy
    auto rc = RegionCompetition::create(n + 1 == lc->values_.size() ? std::move(speed) : speed, one, shift);
    if (!rc) return rc.error();
    lc->fronts_.push_back(std::move(rc).value());
  }
  if (lc->fronts_.size() > 1)
    for (auto& f : lc->fronts_) f->recordFlips();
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
    const uint8_t value = values_.front();
    auto r = rc.run(iterations, ctx, hook ? RegionCompetition::IterationHook([&](int done, double rms, const float* phi) {
      SnakeStatus running = rc.status();
      running.iterations = done;
      running.rmsChange = rms;
      return hook(running, [&] {
        image::LabelVolume m = rc.maskOf(phi);
        for (auto& v : m.data) v = v ? value : 0;
        return m;
      });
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
  std::vector<const float*> running(count, nullptr);
  std::vector<double> rms(count, 0);
  std::vector<char> alive(count, 1);
  std::atomic<bool> stop{false};
  std::atomic<int> meetingAt{0};  // the session's iteration of the meeting the fronts arrive at
  const int start = status().iterations;
  // Where each front is: a running one's level set in its solver, a stopped one's (converged) kept.
  auto current = [&] {
    std::vector<const float*> phi(count);
    for (size_t f = 0; f < count; ++f) phi[f] = alive[f] && running[f] ? running[f] : fronts_[f]->levelSet().data.data();
    return phi;
  };
  auto meet = [&]() noexcept {
    try {
      const auto phi = current();
      renewBarriers(phi, alive);
      SnakeStatus now = status();
      now.iterations = meetingAt;
      now.rmsChange = *std::max_element(rms.begin(), rms.end());
      if (hook && !hook(now, [&] { return labelsOf(phi); })) stop = true;
    } catch (...) {
      stop = true;  // a hook that throws pauses the run rather than ending the process
    }
  };
  if (start % kRound == 0) renewBarriers(current(), alive);  // else the last meeting's barriers hold
  std::barrier sync(std::ptrdiff_t(count), meet);
  std::vector<Result<SnakeStatus>> results(count, Result<SnakeStatus>(SnakeStatus{}));
  {
    std::vector<std::jthread> threads;
    for (size_t f = 0; f < count; ++f)
      threads.emplace_back([&, f] {
        results[f] = fronts_[f]->run(iterations, ctx, [&, f](int done, double change, const float* phi) {
          running[f] = phi;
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

void LabelCompetition::renewBarriers(const std::vector<const float*>& phi, const std::vector<char>& alive) {
  // Since the last meeting a barrier can have changed only where a front crossed a voxel: there
  // alone it is renewed, when every front can say where it did (the whole grid is a pass per
  // front through several volumes, most of an iteration of a large run).
  std::vector<int64_t> changed;
  bool incremental = barriersValid_;
  for (auto& f : fronts_)
    if (auto flips = f->takeFlips()) changed.insert(changed.end(), flips->begin(), flips->end());
    else incremental = false;
  barriersValid_ = true;
  if (incremental) {
    std::sort(changed.begin(), changed.end());
    changed.erase(std::unique(changed.begin(), changed.end()), changed.end());
    const Geometry& g = fronts_.front()->grid();
    const int64_t p = RegionCompetition::kPad;
    const Index3 d{g.dims[0] + 2 * p, g.dims[1] + 2 * p, g.dims[2] + 2 * p};
    std::vector<uint8_t> blocked(changed.size());
    for (size_t f = 0; f < fronts_.size(); ++f) {
      if (!alive[f]) continue;
      for (size_t c = 0; c < changed.size(); ++c) {
        const int64_t o = changed[c], i = o % g.dims[0], j = (o / g.dims[0]) % g.dims[1], k = o / (g.dims[0] * g.dims[1]);
        const int64_t q = (i + p) + d[0] * ((j + p) + d[1] * (k + p));
        bool other = false;
        for (size_t e = 0; e < fronts_.size() && !other; ++e) other = e != f && phi[e][q] <= 0;
        blocked[c] = other;
      }
      fronts_[f]->setBarrierAt(changed, blocked);
    }
    return;
  }
  const size_t n = size_t(fronts_.front()->grid().voxelCount());
  std::vector<uint8_t> claims(n, 0), blocked(n);
  std::vector<image::LabelVolume> held;
  for (size_t f = 0; f < fronts_.size(); ++f) {
    held.push_back(fronts_[f]->maskOf(phi[f]));
    for (size_t v = 0; v < n; ++v) claims[v] = uint8_t(std::min(255, claims[v] + held[f].data[v]));
  }
  for (size_t f = 0; f < fronts_.size(); ++f) {
    if (!alive[f]) continue;
    for (size_t v = 0; v < n; ++v) blocked[v] = claims[v] > held[f].data[v];
    fronts_[f]->setBarrier(blocked);
  }
}

void LabelCompetition::rewind() {
  barriersValid_ = false;
  for (auto& f : fronts_) {
    f->rewind();
    f->setBarrier({});
  }
}

image::LabelVolume LabelCompetition::labels() const {
  std::vector<const float*> phi;
  for (const auto& f : fronts_) phi.push_back(f->levelSet().data.data());
  return labelsOf(phi);
}

image::LabelVolume LabelCompetition::labelsOf(const std::vector<const float*>& phi) const {
  const Geometry& g = fronts_.front()->grid();
  image::LabelVolume out(g);
  const int64_t p = RegionCompetition::kPad;
  const Index3 d{g.dims[0] + 2 * p, g.dims[1] + 2 * p, g.dims[2] + 2 * p};
  contested_ = 0;
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i) {
        const int64_t o = (i + p) + d[0] * ((j + p) + d[1] * (k + p));
        float deepest = std::numeric_limits<float>::max();
        int claimants = 0;
        uint8_t owner = 0;
        for (size_t f = 0; f < fronts_.size(); ++f) {
          const float v = phi[f][o];
          if (v > 0) continue;
          ++claimants;
          if (v < deepest) {
            deepest = v;
            owner = values_[f];
          }
        }
        contested_ += claimants > 1;
        out.at(i, j, k) = owner;
      }
  return out;
}

}  // namespace osteo::segmentation
