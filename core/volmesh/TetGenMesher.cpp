#include "volmesh/TetGenMesher.h"

#include <tetgen.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <spawn.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/syscall.h>
#include <sys/prctl.h>
#include <sstream>
#include <sys/wait.h>
#include <thread>
#include <unistd.h>

#include "base/ParamsJson.h"

extern char** environ;

namespace osteo::volmesh {
namespace {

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


// The volume of a regular tetrahedron of edge L: TetGen's a bound.
double volumeBound(const TetParams& p) { return std::pow(p.sizeMm, 3) / (6.0 * std::sqrt(2.0)); }

}  // namespace

std::string tetgenSwitches(const TetParams& p) {
  char b[128];
  std::snprintf(b, sizeof b, "pYq%.6g/%.6g", p.radiusEdge, p.minDihedral);
  std::string s = b;
  if (p.sizeMm > 0) {
    std::snprintf(b, sizeof b, "a%.6g", volumeBound(p));
    s += b;
  }
  return s + "zQ";  // zero-based indices, quiet
}

Result<TetMesh> tetrahedralize(const surface::Surface& s, const TetParams& p) {
  if (auto v = osteo::validate(p); !v) return v.error();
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

int tetgenWorkerMain(const std::string& inPath, const std::string& outPath, long parentPid) {
  if (parentPid > 0) {
    prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (getppid() != pid_t(parentPid)) return 2;  // the parent died before the line above
  }
  std::ifstream in(inPath, std::ios::binary);
  std::ofstream out(outPath, std::ios::binary | std::ios::trunc);
  auto failWith = [&](const std::string& why) {
    out << 'E' << why;
    out.flush();
    return 2;
  };
  TetParams p;
  surface::Surface s;
  if (!get(in, p.sizeMm) || !get(in, p.radiusEdge) || !get(in, p.minDihedral) || !getVector(in, s.points) ||
      !getVector(in, s.triangles))
    return failWith("cannot read the TetGen input " + inPath);
  auto m = tetrahedralize(s, p);
  if (!m) return failWith(m.error().message);
  out << 'M';
  putVector(out, m->points);
  putVector(out, m->tets);
  return out.flush() ? 0 : 2;
}

Status checkElementCount(const TetParams& p, double volumeMm3) {
  if (p.sizeMm <= 0) return ok();
  const double atLeast = volumeMm3 / volumeBound(p);
  if (atLeast <= p.maxElements) return ok();
  char b[200];
  std::snprintf(b, sizeof b, "a tet size of %g mm would make at least %.3g elements, more than the cap of %.3g: "
                "choose a larger size (or raise max_elements)", p.sizeMm, atLeast, p.maxElements);
  return badInput(b);
}

std::string tetgenWorkerBeside(const std::string& program) {
  const auto slash = program.rfind('/');
  return slash == std::string::npos ? "osteomesh-tetgen" : program.substr(0, slash + 1) + "osteomesh-tetgen";
}

Result<TetMesh> tetrahedralizeInChild(const surface::Surface& s, const TetParams& p, const std::string& program,
                                      const TaskContext& ctx) {
  if (auto v = osteo::validate(p); !v) return v.error();
  if (auto c = checkElementCount(p, surface::signedVolume(s)); !c) return c.error();
  // Anonymous files: gone with the last descriptor, whichever process ends first and however.
  struct Fd {
    int fd;
    ~Fd() {
      if (fd >= 0) close(fd);
    }
  } inFd{int(memfd_create("osteo-tetgen-in", MFD_CLOEXEC))}, outFd{int(memfd_create("osteo-tetgen-out", MFD_CLOEXEC))};
  if (inFd.fd < 0 || outFd.fd < 0) return ioError("cannot create the memory files TetGen's input and output pass through");
  const std::string self = "/proc/self/fd/";
  {
    std::ofstream o(self + std::to_string(inFd.fd), std::ios::binary);
    put(o, p.sizeMm);
    put(o, p.radiusEdge);
    put(o, p.minDihedral);
    putVector(o, s.points);
    putVector(o, s.triangles);
    if (!o.flush()) return ioError("cannot write the TetGen input");
  }
  posix_spawn_file_actions_t files;
  posix_spawn_file_actions_init(&files);
  posix_spawn_file_actions_adddup2(&files, inFd.fd, 3);  // dup2 clears close-on-exec on 3 and 4
  posix_spawn_file_actions_adddup2(&files, outFd.fd, 4);
  const std::string parent = std::to_string(long(getpid()));
  const std::string worker = tetgenWorkerBeside(program);
  const char* argv[] = {worker.c_str(), "/dev/fd/3", "/dev/fd/4", parent.c_str(), nullptr};
  pid_t pid = 0;
  const int spawned = posix_spawnp(&pid, worker.c_str(), &files, nullptr, const_cast<char**>(argv), environ);
  posix_spawn_file_actions_destroy(&files);
  if (spawned != 0) return Error{ErrorKind::Internal, "cannot start the TetGen worker " + worker};
  // Waiting on a descriptor of the child returns as soon as it exits (a sleep between polls of
  // waitpid cost 10 ms on average, a tenth of TetGen's time on a small bone).
  const int exited = int(syscall(SYS_pidfd_open, pid, 0));
  int status = 0;
  const auto t0 = std::chrono::steady_clock::now();
  const std::string tried = "TetGen -" + tetgenSwitches(p) + " on " + std::to_string(s.triangles.size()) + " triangles";
  while (waitpid(pid, &status, WNOHANG) == 0) {
    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (ctx.cancelled() || secs > p.maxSeconds) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      if (exited >= 0) close(exited);
      if (ctx.cancelled()) return cancelledError();
      return badInput(tried + " ran longer than the cap of " + std::to_string(int(p.maxSeconds)) +
                      " s and was stopped: choose a larger size (or raise max_seconds)");
    }
    // TetGen reports nothing while it runs: the fraction is unknown, only the time is.
    ctx.progress(-1.0, "TetGen running, " + std::to_string(int(secs)) + " s");
    if (exited >= 0) {
      pollfd f{exited, POLLIN, 0};
      poll(&f, 1, 20);
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  }
  if (exited >= 0) close(exited);
  if (WIFSIGNALED(status))
    return badInput(tried + " crashed (signal " + std::to_string(WTERMSIG(status)) + ")");
  std::ifstream in(self + std::to_string(outFd.fd), std::ios::binary);
  char tag = 0;
  in.get(tag);
  if (tag == 'E' || WEXITSTATUS(status) != 0) {
    std::stringstream why;
    why << in.rdbuf();
    return badInput(tag == 'E' && !why.str().empty() ? why.str() : tried + " failed");
  }
  TetMesh m;
  if (tag != 'M' || !getVector(in, m.points) || !getVector(in, m.tets))
    return Error{ErrorKind::Internal, "cannot read TetGen's output"};
  m.region.assign(m.tets.size(), 0);
  return m;
}

}  // namespace osteo::volmesh
