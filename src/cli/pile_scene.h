// The pile-1000 recipe (scenes/pile-1000.json, written by
// tools/scenes/generate.mjs) at any number of cubes, for `oba bench pile
// --cubes N`: piles of other sizes, to measure how a frame's stages grow
// with the close pairs (docs/benchmarks.md). Only the command uses it, so it
// lives here, in a library of its own (src/cli/CMakeLists.txt) that the
// tests build too.
//
// The generalisation: N wooden cubes of 0.5 m in a block k = ceil(cbrt(N))
// cubes a side, ceil(N / k²) layers of k x k 0.65 m apart, the top one
// partial (the first N cubes of the recipe's loops: layer by layer, row by
// row); every second layer shifted by ±0.1 m and each cube tilted by up to
// 5 degrees, as in pile-1000; the lowest layer 0.35 m above the floor. The
// box is 0.65 k + 0.7 m wide inside, which leaves the block's tilted
// corners 0.29 m clear of the walls. Its walls are 0.4 m tall for each
// layer of the block, as pile-1000's 4 m for its 10, and never lower than
// pile-1000's in proportion to the depth the cubes' volume would fill the
// floor to, which a larger pile needs: the 0.7 m margin is a smaller part
// of its box's width, so it settles deeper for its layers. The walls'
// height is rounded up to whole centimetres; the ground reaches 0.2 m past
// them.
// At N = 1000 the scene is pile-1000's, body for body and bit for bit
// (tests/cli/pile_scene_test.cpp).
#pragma once

#include <string>

#include "oba/api/scene.h"
#include "oba/scene/scene_loader.h"
#include "oba/util/result.h"

namespace oba::cli {

// Bodies of the box: the ground and four walls.
inline constexpr int kPileBoxBodies = 5;
// The most cubes: a scene holds at most kMaxSceneBodies bodies.
inline constexpr int kMaxPileCubes = kMaxSceneBodies - kPileBoxBodies;

// The pile of `cubes` cubes (1 to kMaxPileCubes), named "pile-<cubes>": the
// box's five static bodies, then the cubes. Refused as oba::Scene refuses a
// body past kMaxSceneBodies.
Result<oba::Scene> pile_scene(int cubes);

// The same pile as a scene file, written as tools/scenes/generate.mjs writes
// its scenes (JSON indented by one space, whole numbers without a decimal
// point, a newline at the end), so that at 1000 cubes it is
// scenes/pile-1000.json byte for byte. `cubes` from 1 to kMaxPileCubes.
std::string pile_scene_file(int cubes);

}  // namespace oba::cli
