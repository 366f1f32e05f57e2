#pragma once
// Edge and vertex adjacency of a triangle surface, shared by validation and repair.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "surface/Surface.h"

namespace osteo::surface {

inline uint64_t edgeKey(int32_t a, int32_t b) {
  const uint32_t lo = uint32_t(std::min(a, b)), hi = uint32_t(std::max(a, b));
  return (uint64_t(lo) << 32) | hi;
}

struct EdgeUse {
  int count = 0;      // triangles using the edge
  int balance = 0;    // +1 per use as lo->hi, -1 per use as hi->lo: 0 when two uses are consistent
  int32_t first = -1, second = -1;  // the first two triangles
};

std::unordered_map<uint64_t, EdgeUse> edgeUses(const Surface& s);

// The nodes joined to each node by an edge, sorted, each once.
std::vector<std::vector<int32_t>> nodeNeighbours(const Surface& s);

// Triangles around each vertex.
std::vector<std::vector<int32_t>> vertexTriangles(const Surface& s);

// Connected components of the triangles (through shared edges used by exactly two triangles);
// returns the component id of each triangle and the number of components.
int connectedTriangleComponents(const Surface& s, const std::unordered_map<uint64_t, EdgeUse>& edges,
                                std::vector<int32_t>& component);

// Six times the volume each component encloses as it is oriented (the divergence theorem; exact
// when it is closed), by the component ids connectedTriangleComponents gave.
std::vector<double> componentVolumes6(const Surface& s, const std::vector<int32_t>& component, int components);

// What keepPieces kept: the components, the triangles it left out, the volume the kept ones enclose
// and that all the pieces enclose (the largest component and every other facing outwards, kept or
// not; cavities are none), summed alike so that they are equal when every piece is kept.
struct KeptPieces {
  int pieces = 0;
  int64_t removedTriangles = 0;
  double keptVolume = 0, piecesVolume = 0;
};

// The triangles of the largest component (through manifold edges), and of every other component
// enclosing at least minVolume as it is oriented (a bone the scan's edge cut in two is two pieces,
// each closed; a cavity's surface, facing into it, encloses a negative volume and is left out), with
// their nodes renumbered.
Surface keepPieces(const Surface& s, double minVolume, KeptPieces* kept = nullptr);
// What keepPieces would keep, without the copy.
KeptPieces countPieces(const Surface& s, double minVolume);

// Vertices whose triangles form more than one fan (bow-ties); each entry lists the fans' triangles.
std::vector<std::pair<int32_t, std::vector<std::vector<int32_t>>>> nonManifoldVertices(const Surface& s);

}  // namespace osteo::surface
