#include "oba/io/atomic_file.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "test_world.h"

namespace oba {
namespace {

std::span<const std::byte> as_bytes(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

size_t entries(const std::filesystem::path& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++n;
  return n;
}

TEST(AtomicFile, WritesAndReplacesLeavingNoTemporary) {
  const std::filesystem::path dir = test::fresh_dir("atomic");
  const std::filesystem::path path = dir / "out.glb";
  const std::string first = "first content";
  Result<size_t> written = write_file_atomically(path, as_bytes(first));
  ASSERT_TRUE(written.ok()) << written.error();
  EXPECT_EQ(written.value(), first.size());
  EXPECT_EQ(slurp(path), first);

  const std::string second(100000, 'x');
  written = write_file_atomically(path, as_bytes(second));
  ASSERT_TRUE(written.ok()) << written.error();
  EXPECT_EQ(slurp(path), second);
  EXPECT_EQ(entries(dir), 1u) << "a temporary file was left behind";
}

TEST(AtomicFile, FailureLeavesTheOldFileAndNoTemporary) {
  const std::filesystem::path dir = test::fresh_dir("atomic_fail");
  const std::filesystem::path path = dir / "out.glb";
  ASSERT_TRUE(write_file_atomically(path, as_bytes("old")).ok());
  // Renaming a file over a non-empty folder fails after the data is written:
  // the last step, so everything before it must be undone.
  const std::filesystem::path blocked = dir / "blocked";
  std::filesystem::create_directories(blocked / "inside");
  const Result<size_t> failed = write_file_atomically(blocked, as_bytes("new"));
  ASSERT_FALSE(failed.ok());
  EXPECT_NE(failed.error().find("rename"), std::string::npos) << failed.error();
  EXPECT_EQ(slurp(path), "old");
  EXPECT_EQ(entries(dir), 2u) << "a temporary file was left behind";

  const Result<size_t> missing = write_file_atomically(dir / "no such folder" / "out.glb", as_bytes("x"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("no such folder"), std::string::npos) << missing.error();
}

}  // namespace
}  // namespace oba
