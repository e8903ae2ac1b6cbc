// Opens a recorded .glb in Blender (when it is installed) and checks, with
// tests/io/blender_import.py, that each body comes in as one object at its
// trajectory's pose in the scene's z-up axes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>

#include "oba/io/gltf_recorder.h"
#include "oba/io/trajectory_writer.h"
#include "test_world.h"

namespace oba {
namespace {

TEST(BlenderImport, EachBodyIsOneObjectAtItsTrajectoryPose) {
  if (std::system("command -v blender > /dev/null 2>&1") != 0) GTEST_SKIP() << "Blender is not installed";

  const std::filesystem::path dir = test::fresh_dir("blender");
  const World start = test::make_test_world();
  World world = start;
  GltfRecorder recorder(world);
  Result<TrajectoryWriter> trajectory = TrajectoryWriter::create(dir / "trajectory.csv", world);
  ASSERT_TRUE(trajectory.ok()) << trajectory.error();
  ASSERT_TRUE(trajectory.value().write_frame(world).ok());
  for (int f = 1; f < 20; ++f) {
    test::move_to_frame(world, start, f);
    recorder.add_frame(world);
    ASSERT_TRUE(trajectory.value().write_frame(world).ok());
  }
  ASSERT_TRUE(recorder.write(dir / "animation.glb").ok());

  const std::string script = std::string(OBA_SOURCE_DIR) + "/tests/io/blender_import.py";
  const std::string command = "blender -b --factory-startup --python-exit-code 1 --python '" + script + "' -- '" +
                              (dir / "animation.glb").string() + "' '" + (dir / "trajectory.csv").string() +
                              "' 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  ASSERT_NE(pipe, nullptr) << command;
  std::string output;
  std::array<char, 4096> buffer;
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int raw = pclose(pipe);
  const int status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  if (status == 77) GTEST_SKIP() << output;
  EXPECT_EQ(status, 0) << output;
  EXPECT_NE(output.find("blender_import: 120 poses"), std::string::npos) << output;
}

}  // namespace
}  // namespace oba
