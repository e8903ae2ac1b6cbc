#include "oba/api/version.h"

namespace oba {

const char* version() { return OBA_VERSION_STRING; }
const char* git_commit() { return OBA_GIT_COMMIT; }

}  // namespace oba
