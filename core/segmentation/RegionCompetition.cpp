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
  int before = 0;  // iterations of the session before this run
  int done = 0, total = 1;
  void Execute(itk::Object* caller, const itk::EventObject& e) override {
    if (!itk::IterationEvent().CheckEvent(&e)) return;
    ++done;
    ctx->progress(double(done) / double(total), "region competition");
    auto* filter = static_cast<Filter*>(caller);
    if (ctx->cancelled()) filter->AbortGenerateDataOn();
    // A hook that asks to stop ends the run after this iteration with its state kept (pause).
    else if (hook && *hook && !(*hook)(before + done, filter->GetRMSChange(), filter->GetOutput()->GetBufferPointer()))
      filter->SetNumberOfIterations(filter->GetElapsedIterations());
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
                           const TaskContext& ctx, const RegionCompetition::IterationHook& hook, int before) {
  auto filter = Filter::New();
  filter->SetNumberOfLayers(3);  // as ITK's segmentation filters: one per dimension
  filter->SetInput(toItk(phi));
  filter->SetDifferenceFunction(function);
  filter->SetNumberOfIterations(iterations);
  filter->SetIsoSurfaceValue(0.0);
  auto observer = CancelObserver::New();
  observer->ctx = &ctx;
  observer->hook = &hook;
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

image::FloatVolume padReplicate(const image::FloatVolume& in, int64_t pad) {
  Geometry g = in.geom;
  for (int a = 0; a < 3; ++a) g.dims[a] += 2 * pad;
  image::FloatVolume out(g);
  const Index3 d = in.geom.dims;
  for (int64_t k = 0; k < g.dims[2]; ++k)
    for (int64_t j = 0; j < g.dims[1]; ++j)
      for (int64_t i = 0; i < g.dims[0]; ++i)
        out.at(i, j, k) = in.at(std::clamp<int64_t>(i - pad, 0, d[0] - 1), std::clamp<int64_t>(j - pad, 0, d[1] - 1),
                                std::clamp<int64_t>(k - pad, 0, d[2] - 1));
  return out;
}

}  // namespace

RegionCompetition::~RegionCompetition() = default;

Result<std::unique_ptr<RegionCompetition>> RegionCompetition::create(image::FloatVolume speed, const SnakeParams& p,
                                                                     const Index3& shift) {
  if (p.bubbles.empty()) return badInput("region_competition: place at least one bubble");
  for (const Bubble& b : p.bubbles) {
    const Index3 local{b.center[0] - shift[0], b.center[1] - shift[1], b.center[2] - shift[2]};
    if (!speed.geom.contains(local))
      return badInput("bubble at " + std::to_string(b.center[0]) + "," + std::to_string(b.center[1]) + "," +
                      std::to_string(b.center[2]) + " lies outside the image" +
                      (shift == Index3{0, 0, 0} ? std::string() : std::string(" region of interest")));
    if (!(b.radiusMm > 0)) return badInput("bubble radius must be positive");
  }
  for (int a = 0; a < 3; ++a)
    if (speed.geom.dims[a] < 3) return badInput("region_competition: the image must be at least 3 voxels in each direction");
  // The sparse field never moves its zero level onto the image's outermost voxels: pad by replicating
  // the border so the contour can reach the ROI's faces, and crop the padding off in mask().
  std::unique_ptr<RegionCompetition> rc(new RegionCompetition);
  rc->params_ = p;
  rc->inner_ = speed.geom;
  rc->speed_ = padReplicate(speed, kPad);
  rc->padShift_ = {shift[0] - kPad, shift[1] - kPad, shift[2] - kPad};
  rc->phi_ = bubbleLevelSet(rc->speed_.geom, p.bubbles, rc->padShift_);
  return rc;
}

struct RegionCompetition::Solver {
  RegionCompetitionFunction::Pointer function;  // ITK's sparse field
  std::unique_ptr<NarrowBand> band;             // or ours
  float* speed = nullptr;                       // the speed the solver reads (barriers write it)
  float blockedSpeed = -1;                      // what a barrier writes there
};

void RegionCompetition::buildSolver() {
  if (solver_) return;
  solver_.reset(new Solver);
  if (params_.solver == LevelSetSolver::NarrowBand) {
    // alpha * sign(P) |P|^n and beta * |P|^m per voxel, as RegionCompetitionFunction weighs them
    // (with m = 0 the curvature weight is one number, not a volume).
    const size_t n = speed_.data.size();
    std::vector<float> prop(n), curv(params_.curvatureExponent != 0 ? n : 0);
    powered(speed_.data.data(), n, params_.propagationExponent, prop.data());
    for (float& v : prop) v *= float(params_.propagation);
    magnitudePowered(speed_.data.data(), curv.size(), params_.curvatureExponent, curv.data());
    for (float& v : curv) v *= float(params_.curvature);
    std::vector<float> adv(params_.advection != 0 ? n : 0);
    powered(speed_.data.data(), adv.size(), params_.advectionExponent, adv.data());
    for (float& v : adv) v *= float(params_.advection);
    std::vector<float>().swap(speed_.data);  // before the band is made: one float volume less at the peak
    solver_->band = std::make_unique<NarrowBand>(phi_, std::move(prop), std::move(curv), float(params_.curvature), std::move(adv));
    solver_->band->recordFlips(recordFlips_);
    solver_->speed = solver_->band->propagation().data();
    solver_->blockedSpeed = float(-params_.propagation);
  } else {
    solver_->function = makeFunction(speed_, params_);
    solver_->speed = solver_->function->GetSpeedImage()->GetBufferPointer();
    std::vector<float>().swap(speed_.data);  // ITK holds its own copy now
  }
}

void RegionCompetition::setBarrier(const std::vector<uint8_t>& blocked) {
  buildSolver();
  float* speed = solver_->speed;
  const Index3 d = phi_.geom.dims, in = inner_.dims;
  if (unblocked_.empty()) {
    if (blocked.empty()) return;
    unblocked_.assign(speed, speed + phi_.data.size());
  }
  for (int64_t k = 0; k < d[2]; ++k)
    for (int64_t j = 0; j < d[1]; ++j)
      for (int64_t i = 0; i < d[0]; ++i) {
        const int64_t o = i + d[0] * (j + d[1] * k);
        // the padding replicates the border voxel's speed, and so its barrier
        const int64_t inner = std::clamp<int64_t>(i - kPad, 0, in[0] - 1) +
                              in[0] * (std::clamp<int64_t>(j - kPad, 0, in[1] - 1) + in[1] * std::clamp<int64_t>(k - kPad, 0, in[2] - 1));
        speed[o] = !blocked.empty() && blocked[size_t(inner)] ? solver_->blockedSpeed : unblocked_[size_t(o)];
      }
}

void RegionCompetition::setBarrierAt(const std::vector<int64_t>& voxels, const std::vector<uint8_t>& blocked) {
  buildSolver();
  float* speed = solver_->speed;
  const Index3 d = phi_.geom.dims, in = inner_.dims;
  if (unblocked_.empty()) {
    if (std::none_of(blocked.begin(), blocked.end(), [](uint8_t b) { return b != 0; })) return;
    unblocked_.assign(speed, speed + phi_.data.size());
  }
  for (size_t v = 0; v < voxels.size(); ++v) {
    const int64_t o = voxels[v];
    const Index3 c{o % in[0], (o / in[0]) % in[1], o / (in[0] * in[1])};
    // The padded voxels that clamp to it (setBarrier's): its copy, and on the grid's border the
    // padding that replicates it.
    int64_t lo[3], hi[3];
    for (int a = 0; a < 3; ++a) {
      lo[a] = c[a] == 0 ? 0 : c[a] + kPad;
      hi[a] = c[a] == in[a] - 1 ? d[a] - 1 : c[a] + kPad;
    }
    for (int64_t z = lo[2]; z <= hi[2]; ++z)
      for (int64_t y = lo[1]; y <= hi[1]; ++y)
        for (int64_t x = lo[0]; x <= hi[0]; ++x) {
          const int64_t p = x + d[0] * (y + d[1] * z);
          speed[p] = blocked[v] ? solver_->blockedSpeed : unblocked_[size_t(p)];
        }
  }
}

std::optional<std::vector<int64_t>> RegionCompetition::takeFlips() {
  if (!recordFlips_ || !solver_ || !solver_->band || std::exchange(rewound_, false)) {
    if (solver_ && solver_->band) solver_->band->takeFlips();
    return std::nullopt;
  }
  const Index3 d = phi_.geom.dims, in = inner_.dims;
  std::vector<int64_t> out;
  for (int64_t p : solver_->band->takeFlips()) {
    const int64_t i = p % d[0] - kPad, j = (p / d[0]) % d[1] - kPad, k = p / (d[0] * d[1]) - kPad;
    if (i >= 0 && j >= 0 && k >= 0 && i < in[0] && j < in[1] && k < in[2]) out.push_back(i + in[0] * (j + in[1] * k));
  }
  return out;
}

Result<SnakeStatus> RegionCompetition::runNarrowBand(int iterations, TaskContext& ctx, const IterationHook& hook) {
  NarrowBand& band = *solver_->band;
  std::vector<int64_t> recent;  // voxels moved in the last kConvergenceChunk iterations
  for (int done = 0; done < iterations; ++done) {
    if (ctx.cancelled()) return cancelledError();
    const NarrowBand::Step step = band.iterate();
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
    if (hook && !hook(status_.iterations, step.rmsChange, phi_.data.data())) break;
  }
  return status_;
}

Result<SnakeStatus> RegionCompetition::run(int iterations, TaskContext& ctx, const IterationHook& hook) {
  if (iterations <= 0 || status_.converged) return status_;
  buildSolver();
  if (solver_->band) return runNarrowBand(iterations, ctx, hook);
  using Sparse = itk::SparseFieldLevelSetImageFilter<ItkImage, ItkImage>;
  // Without a convergence test one solver run does all iterations; with it, chunks of
  // kConvergenceChunk iterations, stopping once the contour has (nearly) stopped moving.
  const bool testing = params_.convergence > 0;
  const int chunk = testing ? kConvergenceChunk : iterations;
  image::FloatVolume before;
  for (int done = 0; done < iterations;) {
    const int n = std::min(chunk, iterations - done);
    if (testing) before = phi_;
    const int sofar = status_.iterations;
    auto r = evolve<Sparse>(solver_->function, phi_, n, ctx, hook, sofar);
    if (!r) return r.error();
    done += n;
    status_.iterations += r->iterations;
    status_.rmsChange = r->rmsChange;
    if (r->iterations < n) break;  // the hook paused it
    if (testing) {
      status_.movedVoxels = double(flippedVoxels(before, phi_)) / double(n);
      status_.converged = status_.movedVoxels < params_.convergence;
      if (status_.converged) break;
    }
  }
  return status_;
}

void RegionCompetition::rewind() {
  // Made again from the bubbles (exactly as at the start) rather than kept: a float volume less.
  phi_ = bubbleLevelSet(phi_.geom, params_.bubbles, padShift_);
  status_ = {};
  rewound_ = true;
  if (solver_ && solver_->band) solver_->band->restart();
}

image::LabelVolume RegionCompetition::mask() const { return maskOf(phi_.data.data()); }

image::LabelVolume RegionCompetition::maskOf(const float* phi) const {
  image::LabelVolume m(inner_);
  const Index3 d = phi_.geom.dims;
  for (int64_t k = 0; k < inner_.dims[2]; ++k)
    for (int64_t j = 0; j < inner_.dims[1]; ++j) {
      const float* row = phi + (kPad + d[0] * ((j + kPad) + d[1] * (k + kPad)));
      uint8_t* out = &m.at(0, j, k);
      for (int64_t i = 0; i < inner_.dims[0]; ++i) out[i] = row[i] <= 0 ? 1 : 0;
    }
  return m;
}

}  // namespace osteo::segmentation
