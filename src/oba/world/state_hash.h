// A fingerprint of the world's state: one number that changes whenever any
// body's position, orientation or momenta change in any bit, so that a test
// or a user sees at once that a build, a setting or a change of code gave
// other results (the state hashes that Box2D's and Jolt's tests fix).
//
// The algorithm, so that anyone can recompute it from trajectory.csv or a
// checkpoint: for every body in world order (static and animated ones too),
// the 13 doubles x, y, z of the position, w, x, y, z of the orientation
// quaternion, x, y, z of the linear momentum p and x, y, z of the angular
// momentum l are taken as their IEEE 754 bit patterns (so 0.0 and -0.0
// differ) and fed least significant byte first, 8 bytes each, to FNV-1a 64
// (offset basis 0xcbf29ce484222325, prime 0x100000001b3). The hash is the
// top 53 bits of the result (h >> 11): an integer below 2^53, exact in a
// double, so stats.csv's readers (read_stats, Python, JavaScript) keep
// every digit of it.
#pragma once

#include <cstdint>

#include "oba/world/world.h"

namespace oba {

std::uint64_t state_hash(const World& world);

}  // namespace oba
