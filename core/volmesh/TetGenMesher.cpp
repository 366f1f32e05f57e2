#include "volmesh/TetGenMesher.h"

#include <tetgen.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <spawn.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "pipeline/ParamsJson.h"

extern char** environ;

namespace osteo::volmesh {
namespace {

namespace fs = std::filesystem;

template <class T>
void put(std::ofstream& o, const T& v) {
  o.write(reinterpret_cast<const char*>(&v), sizeof v);
}
template <class T>
bool get(std::ifstream& in, T& v) {
  return bool(in.read(reinterpret_cast<char*>(&v), sizeof v));
}
template <class T>
void putVector(std::ofstream& o, const std::vector<T>& v) {
  put(o, uint64_t(v.size()));
  o.write(reinterpret_cast<const char*>(v.data()), std::streamsize(v.size() * sizeof(T)));
}
template <class T>
bool getVector(std::ifstream& in, std::vector<T>& v) {
  uint64_t n = 0;
  if (!get(in, n) || n > (uint64_t(1) << 34) / sizeof(T)) return false;
  v.resize(n);
  return bool(in.read(reinterpret_cast<char*>(v.data()), std::streamsize(n * sizeof(T))));
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

std::string tetgenSwitches(const TetParams& p) {
  char b[128];
  std::snprintf(b, sizeof b, "pYq%.6g/%.6g", p.radiusEdge, p.minDihedral);
  std::string s = b;
  if (p.sizeMm > 0) {
    std::snprintf(b, sizeof b, "a%.6g", std::pow(p.sizeMm, 3) / (6.0 * std::sqrt(2.0)));
    s += b;
  }
  return s + "zQ";  // zero-based indices, quiet
}

Result<TetMesh> tetrahedralize(const surface::Surface& s, const TetParams& p) {
  if (auto v = pipeline::validate(p); !v) return v.error();
  if (s.triangles.size() < 4) return badInput("TetGen: the surface has fewer than 4 triangles");
  tetgenio in, out;
  in.firstnumber = 0;
  in.numberofpoints = int(s.points.size());
  in.pointlist = new REAL[3 * s.points.size()];
  for (size_t i = 0; i < s.points.size(); ++i)
    for (int a = 0; a < 3; ++a) in.pointlist[3 * i + a] = s.points[i][a];
  in.numberoffacets = int(s.triangles.size());
  in.facetlist = new tetgenio::facet[s.triangles.size()];
  for (size_t t = 0; t < s.triangles.size(); ++t) {
    tetgenio::facet& f = in.facetlist[t];
    tetgenio::init(&f);
    f.numberofpolygons = 1;
    f.polygonlist = new tetgenio::polygon[1];
    tetgenio::init(&f.polygonlist[0]);
    f.polygonlist[0].numberofvertices = 3;
    f.polygonlist[0].vertexlist = new int[3]{s.triangles[t][0], s.triangles[t][1], s.triangles[t][2]};
  }
  std::string sw = tetgenSwitches(p);
  tetgenbehavior b;
  if (!b.parse_commandline(sw.data())) return Error{ErrorKind::Internal, "TetGen rejected the switches " + sw};
  try {
    ::tetrahedralize(&b, &in, &out);
  } catch (int code) {
    static const char* kReasons[] = {"", "out of memory", "internal error", "self-intersecting surface",
                                     "a very small input feature", "close facets", "overlapping facets"};
    const char* why = code >= 1 && code <= 6 ? kReasons[code] : "unknown error";
    return badInput("TetGen rejected the surface (" + std::string(why) + ", code " + std::to_string(code) + ")");
  }
  if (out.numberoftetrahedra <= 0) return badInput("TetGen produced no tetrahedra (is the surface closed?)");
  TetMesh m;
  m.points.resize(size_t(out.numberofpoints));
  for (int i = 0; i < out.numberofpoints; ++i)
    m.points[i] = {out.pointlist[3 * i], out.pointlist[3 * i + 1], out.pointlist[3 * i + 2]};
  m.tets.resize(size_t(out.numberoftetrahedra));
  for (int t = 0; t < out.numberoftetrahedra; ++t)
    for (int c = 0; c < 4; ++c) m.tets[t][c] = out.tetrahedronlist[t * out.numberofcorners + c];
  m.region.assign(m.tets.size(), 0);
  // Positive volumes (node 4 on the side the face 1-2-3 faces), as Abaqus and Gmsh expect.
  for (auto& t : m.tets)
    if (tetVolume(m, t) < 0) std::swap(t[0], t[1]);
  return m;
}

int tetgenWorkerMain(const std::string& inPath, const std::string& outPath) {
  std::ifstream in(inPath, std::ios::binary);
  TetParams p;
  surface::Surface s;
  if (!get(in, p.sizeMm) || !get(in, p.radiusEdge) || !get(in, p.minDihedral) || !getVector(in, s.points) ||
      !getVector(in, s.triangles)) {
    std::ofstream(outPath + ".err") << "cannot read the TetGen input " << inPath;
    return 2;
  }
  auto m = tetrahedralize(s, p);
  if (!m) {
    std::ofstream(outPath + ".err") << m.error().message;
    return 2;
  }
  std::ofstream out(outPath, std::ios::binary);
  putVector(out, m->points);
  putVector(out, m->tets);
  return out.flush() ? 0 : 2;
}

Result<TetMesh> tetrahedralizeInChild(const surface::Surface& s, const TetParams& p, const std::string& workerExe,
                                      const TaskContext& ctx) {
  if (auto v = pipeline::validate(p); !v) return v.error();
  char tmpl[] = "/tmp/osteo-tetgen-XXXXXX";
  if (!mkdtemp(tmpl)) return ioError("cannot create a temporary folder for TetGen");
  const fs::path dir(tmpl);
  struct Cleanup {
    fs::path d;
    ~Cleanup() {
      std::error_code ec;
      fs::remove_all(d, ec);
    }
  } cleanup{dir};
  const std::string inPath = (dir / "in.bin").string(), outPath = (dir / "out.bin").string();
  {
    std::ofstream o(inPath, std::ios::binary);
    put(o, p.sizeMm);
    put(o, p.radiusEdge);
    put(o, p.minDihedral);
    putVector(o, s.points);
    putVector(o, s.triangles);
    if (!o.flush()) return ioError("cannot write the TetGen input");
  }
  const char* argv[] = {workerExe.c_str(), "tetgen-worker", inPath.c_str(), outPath.c_str(), nullptr};
  pid_t pid = 0;
  if (posix_spawn(&pid, workerExe.c_str(), nullptr, nullptr, const_cast<char**>(argv), environ) != 0)
    return Error{ErrorKind::Internal, "cannot start the TetGen worker " + workerExe};
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (ctx.cancelled()) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return cancelledError();
    }
    // TetGen reports nothing while it runs: the fraction is unknown, only the time is.
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ctx.progress(-1.0, "TetGen running, " + std::to_string(int(secs)) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  if (WIFSIGNALED(status)) return badInput("TetGen crashed (signal " + std::to_string(WTERMSIG(status)) + ")");
  if (WEXITSTATUS(status) != 0) {
    const std::string why = slurp(outPath + ".err");
    return badInput(why.empty() ? "TetGen failed" : why);
  }
  std::ifstream in(outPath, std::ios::binary);
  TetMesh m;
  if (!getVector(in, m.points) || !getVector(in, m.tets)) return Error{ErrorKind::Internal, "cannot read TetGen's output"};
  m.region.assign(m.tets.size(), 0);
  return m;
}

}  // namespace osteo::volmesh
