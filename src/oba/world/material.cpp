#include "oba/world/material.h"

#include <algorithm>
#include <cmath>

namespace oba {

double combined_friction(const Material& a, const Material& b) { return std::sqrt(a.friction * b.friction); }

double combined_restitution(const Material& a, const Material& b) { return std::max(a.restitution, b.restitution); }

}  // namespace oba
