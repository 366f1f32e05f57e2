#pragma once
// Reading what CalculiX wrote: the largest displacement magnitude printed by *NODE PRINT in a .dat.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>

namespace osteo::test {

inline double maxDisplacement(const std::string& dat) {
  std::ifstream in(dat);
  std::string line;
  double best = 0;
  bool inBlock = false;
  while (std::getline(in, line)) {
    if (line.find("displacements") != std::string::npos) {
      inBlock = true;
      continue;
    }
    std::istringstream ls(line);
    long id;
    double u[3];
    if (inBlock && ls >> id >> u[0] >> u[1] >> u[2]) best = std::max(best, std::sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]));
  }
  return best;
}

}  // namespace osteo::test
