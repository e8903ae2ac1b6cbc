#include "oba/api/version.h"

#include "oba/api/git_commit.h"  // generated at build time (cmake/git_commit.cmake)

namespace oba {

const char* version() { return OBA_VERSION_STRING; }
const char* git_commit() { return OBA_GIT_COMMIT; }

}  // namespace oba
