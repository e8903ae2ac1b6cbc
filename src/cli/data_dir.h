// Where `oba` finds the files it needs at run time: the viewer that `oba view`
// and `oba render` serve, and the bundled scenes that `oba bench` knows by
// name.
//
// An installed oba (`cmake --install`, README.md) finds them in
// PREFIX/share/oba/, which it locates from its own executable
// (PREFIX/bin/oba), so that the prefix can be moved; a built one, run from
// its build tree, finds them in the source tree it was built from.
#pragma once

#include <filesystem>

namespace oba::cli {

// share/oba/`folder` of the installation this executable belongs to when
// that exists, else `folder` of the source tree.
std::filesystem::path data_dir(const char* folder);

}  // namespace oba::cli
