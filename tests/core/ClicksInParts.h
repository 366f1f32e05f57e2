#pragma once
// What a user clicks in a bone, from its reference label: a bubble in each of the bone's main parts
// (a vertebra's body and its two sides, a scapula's blade, spine and glenoid), and the same clicks
// as an unsteady hand places them. The realdata tests seed the neck scans with the first; the neck
// clicks benchmark measures how much the Dice per bone depends on where exactly the clicks land.
#include <cstdint>
#include <string>
#include <vector>

#include "image/Volume.h"
#include "segmentation/Bubble.h"

namespace osteo::test {

// Up to `most` bubbles per label of `ref`, each labelled with its bone. The parts are the bone's
// voxels clustered by position into `most` groups (k-means from the deepest voxel and then the voxels
// farthest from the centres so far); each bubble sits in its part's middle (radius: the depth there,
// 1.5-4 mm).
std::vector<segmentation::Bubble> bubblesInParts(const image::LabelVolume& ref, int most);

// Each bubble moved in a random direction by a random distance of up to `mm`, onto the nearest
// voxel of its own bone at least 1.5 mm deep (the deepest, in a bone thinner than that); radius kept.
std::vector<segmentation::Bubble> nudged(const std::vector<segmentation::Bubble>& bubbles, const image::LabelVolume& ref,
                                         uint64_t seed, double mm);

// As osteomesh-cli takes them: " --bubble i,j,k,r_mm,label" each.
std::string bubbleArgs(const std::vector<segmentation::Bubble>& bubbles);

}  // namespace osteo::test
