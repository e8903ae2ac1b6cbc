#include "data_dir.h"

#include <system_error>

namespace oba::cli {

std::filesystem::path data_dir(const char* folder) {
  std::error_code ec;
  // OBA_INSTALL_DATA_DIR is share/oba relative to bin/ (CMake's
  // GNUInstallDirs), so a prefix other than the configured one works too.
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const std::filesystem::path installed = exe.parent_path() / OBA_INSTALL_DATA_DIR / folder;
    if (std::filesystem::is_directory(installed, ec)) return installed.lexically_normal();
  }
  return std::filesystem::path(OBA_SOURCE_DIR) / folder;
}

}  // namespace oba::cli
