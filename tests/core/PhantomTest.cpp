// The limb phantom: deterministic, anatomically ordered tissues, seeds inside the bones.
#include <gtest/gtest.h>

#include "phantom/LimbPhantom.h"

using namespace osteo;

TEST(Phantom, DeterministicFromTheSeed) {
  phantom::LimbPhantomParams p;
  p.nz = 12;
  const auto a = phantom::makeLimbPhantom(p), b = phantom::makeLimbPhantom(p);
  EXPECT_EQ(a.scan.data, b.scan.data);
  EXPECT_EQ(a.truth.data, b.truth.data);
  p.seed = 2;
  EXPECT_NE(phantom::makeLimbPhantom(p).scan.data, a.scan.data);
}

TEST(Phantom, TissuesBonesAndSeeds) {
  phantom::LimbPhantomParams p;
  const auto ph = phantom::makeLimbPhantom(p);
  int64_t tibia = 0, fibula = 0;
  double cortex = 0;
  int64_t nCortex = 0;
  for (size_t i = 0; i < ph.truth.data.size(); ++i) {
    tibia += ph.truth.data[i] == phantom::kTibiaLabel;
    fibula += ph.truth.data[i] == phantom::kFibulaLabel;
    if (ph.truth.data[i] && ph.scan.data[i] > 700) {
      cortex += ph.scan.data[i];
      ++nCortex;
    }
  }
  EXPECT_GT(tibia, 3 * fibula);
  EXPECT_GT(fibula, 1000);
  EXPECT_NEAR(cortex / double(nCortex), 1150, 200);
  EXPECT_LT(ph.scan.at(2, 2, 10), -900);  // air in the corner
  ASSERT_FALSE(ph.tibiaBubbles.empty());
  for (const auto& b : ph.tibiaBubbles) EXPECT_EQ(ph.truth.at(b.center[0], b.center[1], b.center[2]), phantom::kTibiaLabel);
  for (const auto& b : ph.fibulaBubbles) EXPECT_EQ(ph.truth.at(b.center[0], b.center[1], b.center[2]), phantom::kFibulaLabel);
}
