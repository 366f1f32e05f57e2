// The mesh half on a real tibia, side by side with the tools users would otherwise run:
//  - each surface stage against the same filter in ParaView's pvpython (../shared/peers/paraview_surface.py);
//  - tet meshing at L = 2 mm on our remeshed SDS surface, TetGen plus the sliver removal, against the
//    tetgen command line and gmsh -3 on the same surface (../shared/peers/tet_peers.sh).
// Prints times, counts, min/mean rho, the minimum dihedral and the ratios.   mesh_bench [LABELS.nii.gz [LABEL]]
// Without LABELS it segments the right tibia of ../shared/data/vhf-knee first (osteomesh-cli segment).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "export/SurfaceWriters.h"
#include "io/LabelMapFile.h"
#include "surface/SurfaceRecipe.h"
#include "volmesh/Quality.h"
#include "volmesh/TetGenMesher.h"
#include "volmesh/TetImprove.h"

using namespace osteo;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

std::vector<nlohmann::json> jsonLines(const std::string& cmd) {
  std::vector<nlohmann::json> out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char line[4096];
  while (fgets(line, sizeof line, p))
    if (line[0] == '{') {
      std::string text = line;
      // The peers format seconds with bc, which drops the leading zero (".85"): not JSON.
      for (size_t at = text.find(": ."); at != std::string::npos; at = text.find(": .")) text.replace(at, 3, ": 0.");
      try {
        out.push_back(nlohmann::json::parse(text));
      } catch (...) {
      }
    }
  pclose(p);
  return out;
}

// min/mean rho and the minimum dihedral angle of a mesh file read by meshio (the peers' outputs).
struct PeerQuality {
  double minRho = 0, meanRho = 0, minDihedral = 0;
};
PeerQuality peerQuality(const std::string& file) {
  const std::string py =
      "import meshio,numpy as n,sys\n"
      "m=meshio.read(sys.argv[1]);t=[c.data for c in m.cells if c.type=='tetra'][0];p=m.points[t]\n"
      "e=n.stack([n.linalg.norm(p[:,a]-p[:,b],axis=1) for a,b in ((0,1),(0,2),(0,3),(1,2),(1,3),(2,3))])\n"
      "r=e.min(0)/e.max(0)\n"
      "F=((1,2,3),(0,3,2),(0,1,3),(0,2,1));N=[n.cross(p[:,f[1]]-p[:,f[0]],p[:,f[2]]-p[:,f[0]]) for f in F]\n"
      "N=[x/n.maximum(n.linalg.norm(x,axis=1),1e-300)[:,None] for x in N]\n"
      "c=n.max(n.stack([-(N[a]*N[b]).sum(1) for a in range(4) for b in range(a+1,4)]),0)\n"
      "d=n.degrees(n.arccos(n.clip(c,-1,1)))\n"
      "print('{\"min\":%g,\"mean\":%g,\"dihedral\":%g}'%(r.min(),r.mean(),d.min()))\n";
  const fs::path script = fs::temp_directory_path() / "mesh_bench_quality.py";
  std::ofstream(script) << py;
  auto j = jsonLines("/usr/bin/python3 " + script.string() + " " + file + " 2>/dev/null");
  if (j.empty()) return {};
  return {j[0]["min"].get<double>(), j[0]["mean"].get<double>(), j[0]["dihedral"].get<double>()};
}

}  // namespace

int main(int argc, char** argv) {
  const fs::path work = fs::temp_directory_path() / "mesh_bench";
  fs::remove_all(work);
  fs::create_directories(work);
  std::string labelsPath = argc > 1 ? argv[1] : "";
  const int label = argc > 2 ? std::atoi(argv[2]) : 6;
  if (labelsPath.empty()) {
    labelsPath = (work / "tibia.nii.gz").string();
    const std::string cmd = std::string(OSTEO_CLI) + " segment " + OSTEO_DATA + "/vhf-knee --out " + labelsPath +
                            " --preset tibia --replace-defective --roi 80,170,0,279,369,349"
                            " --bubble 200,282,100,12 --bubble 190,277,180,12 --bubble 180,270,260,12 --iterations 200 >/dev/null";
    if (std::system(cmd.c_str()) != 0) {
      std::fprintf(stderr, "mesh_bench: segmentation failed\n");
      return 1;
    }
  }
  auto map = io::readLabelMap(labelsPath);
  if (!map) {
    std::fprintf(stderr, "mesh_bench: %s\n", map.error().message.c_str());
    return 2;
  }
  TaskContext ctx;
  // Ours, Laplacian smoothing as ParaView's Smooth, and with the windowed-sinc default.
  std::map<std::string, std::map<std::string, double>> ours;
  surface::SurfaceResult laplacian;
  for (auto method : {surface::SmoothMethod::Laplacian, surface::SmoothMethod::WindowedSinc}) {
    surface::SurfaceParams p;
    p.label = label;
    p.smooth.method = method;
    auto r = surface::runSurfaceRecipe(map->labels, p, ctx);
    if (!r) {
      std::fprintf(stderr, "mesh_bench: %s\n", r.error().message.c_str());
      return 1;
    }
    const std::string name = method == surface::SmoothMethod::Laplacian ? "laplacian" : "windowed_sinc";
    for (const auto& s : r->stages) ours[name][s.name] = s.seconds;
    if (method == surface::SmoothMethod::Laplacian) laplacian = std::move(r).value();
  }
  const std::string iso = (work / "iso.stl").string(), sds = (work / "sds.stl").string();
  if (!exporter::writeStl(laplacian.iso, iso, true, {}) || !exporter::writeStl(laplacian.final, sds, true, {})) {
    std::fprintf(stderr, "mesh_bench: cannot write the surfaces to %s\n", work.string().c_str());
    return 1;
  }
  std::printf("surface: iso-surface %lld triangles; SDS result %lld triangles\n", (long long)laplacian.iso.triangles.size(),
              (long long)laplacian.final.triangles.size());
  const auto pv = jsonLines("pvpython " + std::string(OSTEO_PEERS) + "/paraview_surface.py " + iso + " sds " +
                            (work / "pv.stl").string() + " 2>/dev/null");
  std::map<std::string, double> paraview;
  for (const auto& j : pv) paraview[j["stage"]] = j["seconds"];
  std::printf("%-20s %12s %14s %12s %8s\n", "stage", "ParaView s", "ours Lapl. s", "ours sinc s", "ratio");
  for (const char* stage : {"smooth", "decimate", "smooth2"}) {
    const double p = paraview.count(stage) ? paraview[stage] : 0;
    std::printf("%-20s %12.3f %14.3f %12.3f %8s\n", stage, p, ours["laplacian"][stage], ours["windowed_sinc"][stage],
                p > 0 ? (std::to_string(ours["laplacian"][stage] / p).substr(0, 5) + "x").c_str() : "n/a");
  }
  if (pv.empty()) std::printf("(pvpython not found: run packaging/bench.sh, which installs python3-paraview for the run)\n");
  std::printf("(ours also validates and repairs: %.3f s)\n", ours["laplacian"]["repair"]);

  // Tetrahedra at L = 2 mm on the same remeshed SDS surface: ours (TetGen -pYq1.4/10 in its child
  // process, then the sliver removal) against the tetgen command line (-pYq1.2) and gmsh -3 (with its
  // default tetrahedron optimiser), as ../shared/peers/tet_peers.sh runs them.
  const double L = 2.0;
  surface::SurfaceParams sp;
  sp.label = label;
  auto t0 = Clock::now();
  auto remeshed = surface::runSurfaceRecipe(map->labels, sp, ctx, L);
  const double surfaceSeconds = since(t0);
  if (!remeshed) {
    std::fprintf(stderr, "mesh_bench: %s\n", remeshed.error().message.c_str());
    return 1;
  }
  const std::string surfaceFile = (work / "remeshed.stl").string();
  if (!exporter::writeStl(remeshed->final, surfaceFile, true, {})) {
    std::fprintf(stderr, "mesh_bench: cannot write %s\n", surfaceFile.c_str());
    return 1;
  }
  // Each mesher three times, alternating, and the median time of each: on this machine one run's
  // time varies by a third from the next.
  constexpr int kRuns = 3;
  volmesh::TetParams tp;
  tp.sizeMm = L;
  std::vector<double> tetgenTimes, improveTimes, ourTimes;
  std::map<std::string, std::vector<double>> peerTimes;
  std::map<std::string, nlohmann::json> peerLast;
  volmesh::ImproveReport ir;
  for (int run = 0; run < kRuns; ++run) {
    t0 = Clock::now();
    auto tets = volmesh::tetrahedralizeInChild(remeshed->final, tp, OSTEO_CLI, ctx);
    tetgenTimes.push_back(since(t0));
    if (!tets) {
      std::fprintf(stderr, "mesh_bench: %s\n", tets.error().message.c_str());
      return 1;
    }
    if (auto st = volmesh::improveMesh(*tets, tp.improve, ctx, ir); !st) return 1;
    improveTimes.push_back(ir.seconds);
    ourTimes.push_back(tetgenTimes.back() + ir.seconds);
    for (const auto& j : jsonLines(std::string(OSTEO_PEERS) + "/tet_peers.sh " + surfaceFile + " " + std::to_string(L) +
                                   " " + (work / "peers").string() + " 2>/dev/null")) {
      const std::string tool = j.value("tool", "?");
      peerTimes[tool].push_back(j.value("seconds", 0.0));
      peerLast[tool] = j;
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  const double tetgenSeconds = median(tetgenTimes), ourTet = median(ourTimes);
  std::printf("\nL = %.1f mm on the remeshed SDS surface (%lld triangles); SDS + remesh %.2f s, TetGen %.2f s, "
              "sliver removal %.2f s: %.2f s in all (goal 10 s); times are medians of %d runs\n",
              L, (long long)remeshed->final.triangles.size(), surfaceSeconds, tetgenSeconds, median(improveTimes),
              surfaceSeconds + ourTet, kRuns);
  std::printf("%-18s %8s %9s %9s %8s %9s %10s\n", "tet mesher", "seconds", "tets", "nodes", "min rho", "mean rho",
              "min dih.");
  std::printf("%-18s %8.2f %9lld %9lld %8.3f %9.3f %10.2f\n", "tetgen (in ours)", tetgenSeconds,
              (long long)ir.before.elements, (long long)ir.before.nodes, ir.before.minRho, ir.before.meanRho,
              ir.before.minDihedral);
  std::printf("%-18s %8.2f %9lld %9lld %8.3f %9.3f %10.2f\n", "osteomesh", ourTet, (long long)ir.after.elements,
              (long long)ir.after.nodes, ir.after.minRho, ir.after.meanRho, ir.after.minDihedral);
  for (const auto& [tool, j] : peerLast) {
    const std::string file = (work / "peers" / (tool == "tetgen" ? "surface.1.ele" : "gmsh.msh")).string();
    const auto q = fs::exists(file) ? peerQuality(file) : PeerQuality{};
    const double secs = median(peerTimes[tool]);
    std::printf("%-18s %8.2f %9lld %9lld %8.3f %9.3f %10.2f   ours/theirs time %.2fx (status %s)\n", tool.c_str(), secs,
                (long long)j.value("tets", 0), (long long)j.value("nodes", 0), q.minRho, q.meanRho, q.minDihedral,
                secs > 0 ? ourTet / secs : 0.0, j["status"].dump().c_str());
  }
  return 0;
}
