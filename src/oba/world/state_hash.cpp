#include "oba/world/state_hash.h"

#include <bit>

namespace oba {
namespace {

constexpr std::uint64_t kFnvOffsetBasis = 0xcbf29ce484222325ULL;
constexpr std::uint64_t kFnvPrime = 0x100000001b3ULL;

// The eight bytes of `value`'s bit pattern, least significant first,
// whatever the machine's byte order.
void add_double(std::uint64_t& h, double value) {
  const auto bits = std::bit_cast<std::uint64_t>(value);
  for (int shift = 0; shift < 64; shift += 8) {
    h ^= (bits >> shift) & 0xffU;
    h *= kFnvPrime;
  }
}

void add_vec(std::uint64_t& h, const Vec3& v) {
  for (int i = 0; i < 3; ++i) add_double(h, v[i]);
}

}  // namespace

std::uint64_t state_hash(const World& world) {
  std::uint64_t h = kFnvOffsetBasis;
  for (const Body& b : world.bodies) {
    add_vec(h, b.x);
    for (const double c : {b.q.w(), b.q.x(), b.q.y(), b.q.z()}) add_double(h, c);
    add_vec(h, b.p);
    add_vec(h, b.l);
  }
  return h >> 11;
}

}  // namespace oba
