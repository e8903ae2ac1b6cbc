// A warning about a scene that loads: something the user likely did not mean
// but that the simulation can run with (a mesh part that is not convex,
// replaced by its larger hull). Kept as data, so that each command prints
// the list its own way (text on standard error, or JSON): a Diagnostic
// (util/result.h), its pointer the JSON pointer (RFC 6901) of the scene entry
// it is about ("" for the root), its message one line without the file and
// pointer.
#pragma once

#include "oba/util/result.h"

namespace oba {

using SceneWarning = Diagnostic;

}  // namespace oba
