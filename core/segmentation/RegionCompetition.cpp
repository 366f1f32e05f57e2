// The one translation unit that instantiates ITK's level-set templates (they cost ~10 s to compile).
#include "segmentation/RegionCompetition.h"

#include <itkCommand.h>
#include <itkImage.h>
#include <itkSegmentationLevelSetFunction.h>
#include <itkSparseFieldLevelSetImageFilter.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "segmentation/NarrowBand.h"
#include "segmentation/OwnerMap.h"
#include "segmentation/SpeedField.h"

namespace osteo::segmentation {
namespace {

using ItkImage = itk::Image<float, 3>;

// ITK-SNAP's advanced exponents: sign(P) |P|^n (n = 1: P itself), for the propagation and advection;
// |P|^n for the curvature.
void powered(const float* in, size_t n, double exponent, float* out) {
  if (n == 0) return;  // an empty output (no advection) may be a null pointer, which memcpy must not get
  if (exponent == 1) {
    std::memcpy(out, in, n * sizeof(float));
    return;
  }
  for (size_t i = 0; i < n; ++i) out[i] = std::copysign(float(std::pow(std::abs(in[i]), exponent)), in[i]);
}
void magnitudePowered(const float* in, size_t n, double exponent, float* out) {
  for (size_t i = 0; i < n; ++i) out[i] = float(std::pow(std::abs(in[i]), exponent));
}

// Region competition: the speed is the probability map itself and the curvature term keeps the
// base class's unit curvature speed.
class RegionCompetitionFunction : public itk::SegmentationLevelSetFunction<ItkImage, ItkImage> {
 public:
  using Self = RegionCompetitionFunction;
  using Superclass = itk::SegmentationLevelSetFunction<ItkImage, ItkImage>;
  using Pointer = itk::SmartPointer<Self>;
  itkNewMacro(Self);

  // ITK-SNAP's advanced exponents: each force is weighted by |P|^n (the sign of P kept for the
  // propagation and advection). n = 1, 0, 1 is the plain region competition of eq. 6.1.
  double propagationExponent = 1, curvatureExponent = 0, advectionExponent = 1;

  void CalculateSpeedImage() override {
    const ItkImage* f = GetFeatureImage();
    const size_t n = f->GetBufferedRegion().GetNumberOfPixels();
    powered(f->GetBufferPointer(), n, propagationExponent, GetSpeedImage()->GetBufferPointer());
    if (curvatureExponent != 0) {
      curvatureImage_ = ItkImage::New();
      curvatureImage_->CopyInformation(f);
      curvatureImage_->SetRegions(f->GetBufferedRegion());
      curvatureImage_->Allocate();
      magnitudePowered(f->GetBufferPointer(), n, curvatureExponent, curvatureImage_->GetBufferPointer());
    }
  }
  ScalarValueType CurvatureSpeed(const NeighborhoodType& nb, const FloatOffsetType&, GlobalDataStruct* = nullptr) const override {
    return curvatureImage_ ? curvatureImage_->GetPixel(nb.GetIndex()) : 1.0;
  }
  // Advection along grad P by central differences (per mm): the front is drawn up the probability.
  void CalculateAdvectionImage() override {
    const ItkImage* f = GetFeatureImage();
    VectorImageType* adv = GetAdvectionImage();
    const auto size = f->GetBufferedRegion().GetSize();
    const auto sp = f->GetSpacing();
    std::vector<float> pv(f->GetBufferedRegion().GetNumberOfPixels());
    powered(f->GetBufferPointer(), pv.size(), advectionExponent, pv.data());
    const float* p = pv.data();
    auto* out = adv->GetBufferPointer();
    const int64_t nx = size[0], ny = size[1], nz = size[2];
    const int64_t stride[3] = {1, nx, nx * ny};
    const int64_t n[3] = {nx, ny, nz};
    for (int64_t k = 0; k < nz; ++k)
      for (int64_t j = 0; j < ny; ++j)
        for (int64_t i = 0; i < nx; ++i) {
          const int64_t idx[3] = {i, j, k}, o = i + nx * (j + ny * k);
          for (int a = 0; a < 3; ++a) {
            const int64_t lo = idx[a] > 0 ? o - stride[a] : o, hi = idx[a] + 1 < n[a] ? o + stride[a] : o;
            const double h = double((hi - lo) / stride[a]) * sp[a];
            out[o][a] = h > 0 ? float((p[hi] - p[lo]) / h) : 0.0f;
          }
        }
  }

 private:
  ItkImage::Pointer curvatureImage_;

 protected:
  RegionCompetitionFunction() = default;
};

ItkImage::Pointer toItk(const image::FloatVolume& v) {
  auto img = ItkImage::New();
  ItkImage::SizeType size;
  ItkImage::SpacingType spacing;
  for (int a = 0; a < 3; ++a) {
    size[a] = v.geom.dims[a];
    spacing[a] = v.geom.spacing[a];
  }
  img->SetRegions(ItkImage::RegionType(size));
  img->SetSpacing(spacing);
  img->Allocate();
  std::memcpy(img->GetBufferPointer(), v.data.data(), v.data.size() * sizeof(float));
  return img;
}

class CancelObserver : public itk::Command {
 public:
  using Self = CancelObserver;
  using Pointer = itk::SmartPointer<Self>;
  using Filter = itk::FiniteDifferenceImageFilter<ItkImage, ItkImage>;
  itkNewMacro(Self);
  const TaskContext* ctx = nullptr;
  const RegionCompetition::IterationHook* hook = nullptr;
  const float** live = nullptr;  // where the hook's caller reads the running level set
  int before = 0;  // iterations of the session before this run
  int done = 0, total = 1;
  void Execute(itk::Object* caller, const itk::EventObject& e) override {
    if (!itk::IterationEvent().CheckEvent(&e)) return;
    ++done;
    ctx->progress(double(done) / double(total), "region competition");
    auto* filter = static_cast<Filter*>(caller);
    if (ctx->cancelled()) filter->AbortGenerateDataOn();
    // A hook that asks to stop ends the run after this iteration with its state kept (pause).
    else if (hook && *hook) {
      *live = filter->GetOutput()->GetBufferPointer();
      const bool go = (*hook)(before + done, filter->GetRMSChange());
      *live = nullptr;
      if (!go) filter->SetNumberOfIterations(filter->GetElapsedIterations());
    }
  }
  void Execute(const itk::Object*, const itk::EventObject&) override {}
};

RegionCompetitionFunction::Pointer makeFunction(const image::FloatVolume& speed, const SnakeParams& p) {
  auto function = RegionCompetitionFunction::New();
  function->SetFeatureImage(toItk(speed));
  function->SetPropagationWeight(p.propagation);
  function->SetCurvatureWeight(p.curvature);
  function->SetAdvectionWeight(p.advection);
  function->propagationExponent = p.propagationExponent;
  function->curvatureExponent = p.curvatureExponent;
  function->advectionExponent = p.advectionExponent;
  function->AllocateSpeedImage();
  function->CalculateSpeedImage();
  if (p.advection != 0) {
    function->AllocateAdvectionImage();
    function->CalculateAdvectionImage();
  }
  RegionCompetitionFunction::RadiusType radius;
  radius.Fill(1);  // the face-connected neighbourhood the curvature needs
  function->Initialize(radius);
  function->SetFeatureImage(nullptr);  // the speed (and advection) images hold all the solver needs
  return function;
}

// Runs `iterations` of the solver from phi, in place; phi is untouched on failure or cancel.
template <class Filter>
Result<SnakeStatus> evolve(RegionCompetitionFunction* function, image::FloatVolume& phi, int iterations,
                           const TaskContext& ctx, const RegionCompetition::IterationHook& hook, int before,
                           const float*& live) {
  auto filter = Filter::New();
  filter->SetNumberOfLayers(3);  // as ITK's segmentation filters: one per dimension
  filter->SetInput(toItk(phi));
  filter->SetDifferenceFunction(function);
  filter->SetNumberOfIterations(iterations);
  filter->SetIsoSurfaceValue(0.0);
  auto observer = CancelObserver::New();
  observer->ctx = &ctx;
  observer->hook = &hook;
  observer->live = &live;
  observer->before = before;
  observer->total = iterations;
  filter->AddObserver(itk::IterationEvent(), observer);
  try {
    filter->Update();
  } catch (const itk::ProcessAborted&) {
    return cancelledError();
  } catch (const itk::ExceptionObject& e) {
    return Error{ErrorKind::Internal, std::string("level set: ") + e.GetDescription()};
  }
  std::memcpy(phi.data.data(), filter->GetOutput()->GetBufferPointer(), phi.data.size() * sizeof(float));
  SnakeStatus s;
  s.iterations = int(filter->GetElapsedIterations());
  s.rmsChange = filter->GetRMSChange();
  return s;
}

int64_t flippedVoxels(const image::FloatVolume& a, const image::FloatVolume& b) {
  int64_t n = 0;
  for (size_t i = 0; i < a.data.size(); ++i) n += (a.data[i] <= 0) != (b.data[i] <= 0);
  return n;
}

// P on the grid padded by `pad` voxels, the border replicated: ITK's speed image.
image::FloatVolume paddedProbability(const SpeedField& speed, const Geometry& padded, int64_t pad) {
  image::FloatVolume out(padded);
  const Index3 d = speed.grid().dims;
  for (int64_t k = 0; k < padded.dims[2]; ++k)
    for (int64_t j = 0; j < padded.dims[1]; ++j)
      for (int64_t i = 0; i < padded.dims[0]; ++i)
        out.at(i, j, k) = speed.probability(speed.at(std::clamp<int64_t>(i - pad, 0, d[0] - 1),
                                                     std::clamp<int64_t>(j - pad, 0, d[1] - 1),
                                                     std::clamp<int64_t>(k - pad, 0, d[2] - 1)));
  return out;
}

}  // namespace

struct RegionCompetition::Itk {
  RegionCompetitionFunction::Pointer function;  // built on the first run
  image::FloatVolume phi;                       // the full level set, on the padded grid
  std::vector<float> unblocked;                 // its speed before any barrier (kept once one is set)
  const float* live = nullptr;                  // the running level set while a hook runs
  const float* current() const { return live ? live : phi.data.data(); }
};

RegionCompetition::~RegionCompetition() = default;

Result<std::unique_ptr<RegionCompetition>> RegionCompetition::create(image::FloatVolume speed, const SnakeParams& p,
                                                                     const Index3& shift) {
  return create(std::make_shared<const SpeedField>(SpeedSource(std::move(speed)), p), p, shift);
}

Result<std::unique_ptr<RegionCompetition>> RegionCompetition::create(std::shared_ptr<const SpeedField> speed,
                                                                     const SnakeParams& p, const Index3& shift) {
  const Geometry& g = speed->grid();
  if (p.bubbles.empty()) return badInput("region_competition: place at least one bubble");
  for (const Bubble& b : p.bubbles) {
    const Index3 local{b.center[0] - shift[0], b.center[1] - shift[1], b.center[2] - shift[2]};
    if (!g.contains(local))
      return badInput("bubble at " + std::to_string(b.center[0]) + "," + std::to_string(b.center[1]) + "," +
                      std::to_string(b.center[2]) + " lies outside the image" +
                      (shift == Index3{0, 0, 0} ? std::string() : std::string(" region of interest")));
    if (!(b.radiusMm > 0)) return badInput("bubble radius must be positive");
  }
  for (int a = 0; a < 3; ++a)
    if (g.dims[a] < 3) return badInput("region_competition: the image must be at least 3 voxels in each direction");
  // The sparse field never moves its zero level onto the image's outermost voxels: the level set's
  // grid is padded (the padding reads the border's speed) so the contour can reach the ROI's faces,
  // and mask() crops the padding off.
  std::unique_ptr<RegionCompetition> rc(new RegionCompetition);
  rc->params_ = p;
  rc->inner_ = g;
  rc->padded_ = g;
  for (int a = 0; a < 3; ++a) rc->padded_.dims[a] += 2 * kPad;
  rc->padShift_ = {shift[0] - kPad, shift[1] - kPad, shift[2] - kPad};
  rc->speed_ = std::move(speed);
  if (p.solver == LevelSetSolver::NarrowBand)
    rc->band_ = std::make_unique<NarrowBand>(bubbleBlocks(rc->padded_, p.bubbles, rc->padShift_, NarrowBand::farFor(g)),
                                             rc->speed_, kPad);
  else {
    rc->itk_ = std::make_unique<Itk>();
    rc->itk_->phi = bubbleLevelSet(rc->padded_, p.bubbles, rc->padShift_);
  }
  return rc;
}

void RegionCompetition::buildItk() {
  if (itk_->function) return;
  itk_->function = makeFunction(paddedProbability(*speed_, padded_, kPad), params_);
}

void RegionCompetition::recordFlips() {
  recordFlips_ = true;
  if (band_) band_->recordFlips(true);
}

void RegionCompetition::setOwners(const OwnerMap* owners, uint8_t self) {
  owners_ = owners;
  self_ = self;
  if (band_) band_->setOwners(owners, self);
}

void RegionCompetition::ownersChanged(const std::vector<int64_t>* voxels) {
  if (band_) return;  // the narrow band reads the map itself
  // ITK's solver reads its own speed image: the barriers are written into it, the speed before
  // them kept to lift them again.
  buildItk();
  float* speed = itk_->function->GetSpeedImage()->GetBufferPointer();
  const size_t n = size_t(padded_.voxelCount());
  if (itk_->unblocked.empty()) itk_->unblocked.assign(speed, speed + n);
  const Index3 d = padded_.dims, in = inner_.dims;
  auto write = [&](int64_t p, const Index3& c) {  // c: the voxel of the caller's grid p reads
    const uint8_t owner = owners_ ? owners_->at(c[0], c[1], c[2]) : 0;
    speed[p] = owner != 0 && owner != self_ ? -1.0f : itk_->unblocked[size_t(p)];
  };
  if (!voxels) {
    for (int64_t k = 0; k < d[2]; ++k)
      for (int64_t j = 0; j < d[1]; ++j)
        for (int64_t i = 0; i < d[0]; ++i)
          // the padding replicates the border voxel's speed, and so its barrier
          write(padded_.offset(i, j, k), {std::clamp<int64_t>(i - kPad, 0, in[0] - 1), std::clamp<int64_t>(j - kPad, 0, in[1] - 1),
                                          std::clamp<int64_t>(k - kPad, 0, in[2] - 1)});
    return;
  }
  for (int64_t v : *voxels) {
    const Index3 c{v % in[0], (v / in[0]) % in[1], v / (in[0] * in[1])};
    // The padded voxels that clamp to it: its copy, and on the grid's border the padding that
    // replicates it.
    int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = c[a] == 0 ? 0 : c[a] + kPad;
      hi[a] = c[a] == in[a] - 1 ? d[a] - 1 : c[a] + kPad;
    }
    for (int64_t z = lo[2]; z <= hi[2]; ++z)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t x = lo[0]; x <= hi[0]; ++x) write(padded_.offset(x, y, z), c);
  }
}

std::optional<std::vector<int64_t>> RegionCompetition::takeFlips() {
  if (!recordFlips_ || !band_ || std::exchange(rewound_, false)) {
    if (band_) band_->takeFlips();
    return std::nullopt;
  }
  return band_->takeFlips();
}

Result<SnakeStatus> RegionCompetition::runNarrowBand(int iterations, TaskContext& ctx, const IterationHook& hook) {
  std::vector<int64_t> recent;  // voxels moved in the last kConvergenceChunk iterations
  for (int done = 0; done < iterations; ++done) {
    if (ctx.cancelled()) return cancelledError();
    const NarrowBand::Step step = band_->iterate();
    ++status_.iterations;
    status_.rmsChange = step.rmsChange;
    recent.push_back(step.moved);
    if (recent.size() > size_t(kConvergenceChunk)) recent.erase(recent.begin());
    int64_t sum = 0;
    for (int64_t m : recent) sum += m;
    status_.movedVoxels = double(sum) / double(recent.size());
    ctx.progress(double(done + 1) / double(iterations), "region competition");
    if (params_.convergence > 0 && recent.size() == size_t(kConvergenceChunk) && status_.movedVoxels < params_.convergence) {
      status_.converged = true;
      break;
    }
    if (hook && !hook(status_.iterations, step.rmsChange)) break;
  }
  return status_;
}

Result<SnakeStatus> RegionCompetition::run(int iterations, TaskContext& ctx, const IterationHook& hook) {
  if (iterations <= 0 || status_.converged) return status_;
  if (band_) return runNarrowBand(iterations, ctx, hook);
  buildItk();
  using Sparse = itk::SparseFieldLevelSetImageFilter<ItkImage, ItkImage>;
  // Without a convergence test one solver run does all iterations; with it, chunks of
  // kConvergenceChunk iterations, stopping once the contour has (nearly) stopped moving.
  const bool testing = params_.convergence > 0;
  const int chunk = testing ? kConvergenceChunk : iterations;
  image::FloatVolume before;
  for (int done = 0; done < iterations;) {
    const int n = std::min(chunk, iterations - done);
    if (testing) before = itk_->phi;
    const int sofar = status_.iterations;
    auto r = evolve<Sparse>(itk_->function, itk_->phi, n, ctx, hook, sofar, itk_->live);
    if (!r) return r.error();
    done += n;
    status_.iterations += r->iterations;
    status_.rmsChange = r->rmsChange;
    if (r->iterations < n) break;  // the hook paused it
    if (testing) {
      status_.movedVoxels = double(flippedVoxels(before, itk_->phi)) / double(n);
      status_.converged = status_.movedVoxels < params_.convergence;
      if (status_.converged) break;
    }
  }
  return status_;
}

void RegionCompetition::rewind() {
  // Made again from the bubbles (exactly as at the start) rather than kept.
  if (band_) band_->restart(bubbleBlocks(padded_, params_.bubbles, padShift_, NarrowBand::farFor(inner_)));
  else itk_->phi = bubbleLevelSet(padded_, params_.bubbles, padShift_);
  status_ = {};
  rewound_ = true;
}

template <class F>
void RegionCompetition::forEachInside(F f) const {
  const Index3 in = inner_.dims;
  if (itk_) {
    const float* phi = itk_->current();
    for (int64_t k = 0; k < in[2]; ++k)
      for (int64_t j = 0; j < in[1]; ++j) {
        const float* row = phi + padded_.offset(kPad, j + kPad, k + kPad);
        for (int64_t i = 0; i < in[0]; ++i)
          if (row[i] <= 0) f(i, j, k);
      }
    return;
  }
  // Block by block: a block wholly outside is skipped, one wholly inside needs no values.
  const BlockLevelSet& ls = band_->levelSet();
  for (int64_t b = 0; b < ls.blockCount(); ++b) {
    if (ls.wholly(b, false)) continue;
    const bool all = ls.wholly(b, true);
    for (int64_t o = b * BlockLevelSet::kCells; o < (b + 1) * BlockLevelSet::kCells; ++o) {
      const Index3 c = ls.coords(o);
      const int64_t i = c[0] - kPad, j = c[1] - kPad, k = c[2] - kPad;
      if (i < 0 || j < 0 || k < 0 || i >= in[0] || j >= in[1] || k >= in[2]) continue;
      if (all || ls.phi(o) <= 0) f(i, j, k);
    }
  }
}

image::LabelVolume RegionCompetition::mask() const {
  image::LabelVolume m(inner_);
  forEachInside([&](int64_t i, int64_t j, int64_t k) { m.at(i, j, k) = 1; });
  return m;
}

void RegionCompetition::addClaims(image::LabelVolume& map, const Index3& first, uint8_t code) const {
  const Index3 d = map.geom.dims;
  forEachInside([&](int64_t i, int64_t j, int64_t k) {
    const int64_t x = i - first[0], y = j - first[1], z = k - first[2];
    if (x < 0 || y < 0 || z < 0 || x >= d[0] || y >= d[1] || z >= d[2]) return;
    uint8_t& v = map.at(x, y, z);
    v = OwnerMap::claimed(v, code);
  });
}

void RegionCompetition::addClaims(OwnerMap& map, uint8_t code) const {
  forEachInside([&](int64_t i, int64_t j, int64_t k) { map.claim(i, j, k, code); });
}

image::Box RegionCompetition::extent() const {
  const Index3 in = inner_.dims;
  image::Box box = image::Box::none(in);
  auto include = [&](const Index3& lo, const Index3& hi) {  // clipped to the grid
    box.include({std::max<int64_t>(lo[0], 0), std::max<int64_t>(lo[1], 0), std::max<int64_t>(lo[2], 0)},
                {std::min(hi[0], in[0] - 1), std::min(hi[1], in[1] - 1), std::min(hi[2], in[2] - 1)});
  };
  if (itk_) {
    forEachInside([&](int64_t i, int64_t j, int64_t k) { include({i, j, k}, {i, j, k}); });
    return box;
  }
  // The blocks not wholly outside, on the caller's grid (to a block: no voxel is read).
  const BlockLevelSet& ls = band_->levelSet();
  for (int64_t b = 0; b < ls.blockCount(); ++b) {
    if (ls.wholly(b, false)) continue;
    const Index3 c = ls.coords(b * BlockLevelSet::kCells);
    const Index3 lo{c[0] - kPad, c[1] - kPad, c[2] - kPad};
    const Index3 hi{lo[0] + BlockLevelSet::kSide - 1, lo[1] + BlockLevelSet::kSide - 1, lo[2] + BlockLevelSet::kSide - 1};
    if (hi[0] >= 0 && hi[1] >= 0 && hi[2] >= 0 && lo[0] < in[0] && lo[1] < in[1] && lo[2] < in[2]) include(lo, hi);
  }
  return box;
}

float RegionCompetition::value(int64_t v) const {
  const Index3 in = inner_.dims;
  const int64_t i = v % in[0] + kPad, j = (v / in[0]) % in[1] + kPad, k = v / (in[0] * in[1]) + kPad;
  return itk_ ? itk_->current()[padded_.offset(i, j, k)] : band_->levelSet().phi(band_->levelSet().offset(i, j, k));
}

int64_t RegionCompetition::levelSetBytes() const {
  if (itk_) return int64_t(itk_->phi.data.size() * sizeof(float));
  return band_->levelSet().storedBlocks() * BlockLevelSet::kCells * int64_t(sizeof(float) + sizeof(int8_t));
}

}  // namespace osteo::segmentation
