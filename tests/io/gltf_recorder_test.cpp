#include "oba/io/gltf_recorder.h"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <tiny_gltf.h>

#include <array>
#include <cstdio>
#include <cstring>

#include "oba/io/atomic_file.h"
#include "oba/io/gltf_axes.h"
#include "oba/io/trajectory_reader.h"
#include "oba/io/trajectory_writer.h"
#include "test_world.h"

namespace oba {
namespace {

tinygltf::Model parse(const std::string& glb) {
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  const bool ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()),
                                              static_cast<unsigned>(glb.size()));
  EXPECT_TRUE(ok) << err;
  EXPECT_TRUE(warn.empty()) << warn;
  return model;
}

// The float values behind a float accessor, `width` per element.
std::vector<float> floats(const tinygltf::Model& model, int accessor_index, int width) {
  const tinygltf::Accessor& a = model.accessors[static_cast<size_t>(accessor_index)];
  EXPECT_EQ(a.componentType, TINYGLTF_COMPONENT_TYPE_FLOAT);
  const tinygltf::BufferView& view = model.bufferViews[static_cast<size_t>(a.bufferView)];
  const std::vector<unsigned char>& data = model.buffers[static_cast<size_t>(view.buffer)].data;
  std::vector<float> out(a.count * static_cast<size_t>(width));
  std::memcpy(out.data(), data.data() + view.byteOffset + a.byteOffset, out.size() * sizeof(float));
  return out;
}

// The sampler output of node `node`'s channel for `path`, or -1.
int channel_output(const tinygltf::Animation& animation, int node, const std::string& path) {
  for (const tinygltf::AnimationChannel& c : animation.channels) {
    if (c.target_node == node && c.target_path == path) {
      return animation.samplers[static_cast<size_t>(c.sampler)].output;
    }
  }
  return -1;
}

struct RecordedRun {
  World start;
  std::string glb;
  Trajectory trajectory;
};

// The test motion for `frames` frames, recorded as a .glb and a trajectory.
RecordedRun record_run(int frames, const std::filesystem::path& dir) {
  RecordedRun run{test::make_test_world(), {}, {}};
  World world = run.start;
  GltfRecorder recorder(world);
  Result<TrajectoryWriter> trajectory = TrajectoryWriter::create(dir / "trajectory.csv", world);
  EXPECT_TRUE(trajectory.ok()) << trajectory.error();
  EXPECT_TRUE(trajectory.value().write_frame(world).ok());
  for (int f = 1; f < frames; ++f) {
    test::move_to_frame(world, run.start, f);
    recorder.add_frame(world);
    EXPECT_TRUE(trajectory.value().write_frame(world).ok());
  }
  EXPECT_EQ(recorder.frame_count(), frames);
  run.glb = recorder.glb();
  Result<Trajectory> read = read_trajectory(dir / "trajectory.csv");
  EXPECT_TRUE(read.ok()) << read.error();
  run.trajectory = std::move(read).value();
  return run;
}

TEST(GltfRecorder, OneNodePerBodyWithItsPartsAndColour) {
  const World world = test::make_test_world();
  const tinygltf::Model model = parse(GltfRecorder(world).glb());
  ASSERT_EQ(model.nodes.size(), world.bodies.size());
  ASSERT_EQ(model.scenes.size(), 1u);
  EXPECT_EQ(model.scenes[0].nodes.size(), world.bodies.size());  // all at the root: no parent objects
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const Body& b = world.bodies[i];
    const tinygltf::Node& node = model.nodes[i];
    EXPECT_EQ(node.name, b.name);
    EXPECT_TRUE(node.children.empty());
    const tinygltf::Mesh& mesh = model.meshes[static_cast<size_t>(node.mesh)];
    const std::vector<ConvexPart>& parts = world.shape_of(b).parts();
    ASSERT_EQ(mesh.primitives.size(), parts.size()) << b.name;
    for (size_t k = 0; k < parts.size(); ++k) {
      const tinygltf::Primitive& p = mesh.primitives[k];
      const tinygltf::Material& m = model.materials[static_cast<size_t>(p.material)];
      EXPECT_EQ(m.pbrMetallicRoughness.baseColorFactor, (std::vector<double>{b.color.x(), b.color.y(), b.color.z(), 1}));
      // The part's vertices in body coordinates, in glTF axes, bound the positions.
      const tinygltf::Accessor& pos = model.accessors[static_cast<size_t>(p.attributes.at("POSITION"))];
      Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
      const std::vector<Vec3> corners = parts[k].is_sphere()
                                            ? std::vector<Vec3>{parts[k].center - Vec3::Constant(parts[k].radius),
                                                                parts[k].center + Vec3::Constant(parts[k].radius)}
                                            : parts[k].polyhedron.vertices();
      for (const Vec3& c : corners) {
        lo = lo.cwiseMin(to_gltf_axes(c));
        hi = hi.cwiseMax(to_gltf_axes(c));
      }
      for (int d = 0; d < 3; ++d) {
        EXPECT_NEAR(pos.minValues[static_cast<size_t>(d)], lo[d], 1e-6) << b.name;
        EXPECT_NEAR(pos.maxValues[static_cast<size_t>(d)], hi[d], 1e-6) << b.name;
      }
    }
    // The node's own transform is the pose, in double precision.
    const Vec3 x = to_gltf_axes(b.x);
    EXPECT_EQ(node.translation, (std::vector<double>{x.x(), x.y(), x.z()}));
    const std::array<double, 4> r = to_gltf_rotation(b.q.normalized());
    EXPECT_EQ(node.rotation, std::vector<double>(r.begin(), r.end()));
  }
  // "cube a" and "cube b" share shape and colour, hence one mesh.
  EXPECT_EQ(model.nodes[1].mesh, model.nodes[2].mesh);
  EXPECT_NE(model.nodes[1].mesh, model.nodes[3].mesh);
  EXPECT_EQ(model.meshes.size(), world.bodies.size() - 1);
}

TEST(GltfRecorder, AnimationSamplesAreTheTrajectory) {
  const int frames = 13;
  const RecordedRun run = record_run(frames, test::fresh_dir("gltf_anim"));
  const tinygltf::Model model = parse(run.glb);
  ASSERT_EQ(model.animations.size(), 1u);
  const tinygltf::Animation& animation = model.animations[0];
  const double dt = run.start.settings.frame_time;

  ASSERT_EQ(run.trajectory.frames.size(), static_cast<size_t>(frames));
  bool sign_flipped = false;  // the world's own quaternion changed hemisphere somewhere
  for (size_t i = 0; i < run.start.bodies.size(); ++i) {
    const int translation = channel_output(animation, static_cast<int>(i), "translation");
    const int rotation = channel_output(animation, static_cast<int>(i), "rotation");
    if (run.start.bodies[i].kind == BodyKind::kStatic) {
      EXPECT_EQ(translation, -1);
      EXPECT_EQ(rotation, -1);
      continue;
    }
    ASSERT_GE(translation, 0);
    ASSERT_GE(rotation, 0);
    const std::vector<float> xs = floats(model, translation, 3);
    const std::vector<float> qs = floats(model, rotation, 4);
    ASSERT_EQ(xs.size(), 3u * frames);
    ASSERT_EQ(qs.size(), 4u * frames);
    for (const tinygltf::AnimationSampler& s : animation.samplers) EXPECT_EQ(s.interpolation, "LINEAR");
    for (size_t f = 0; f < static_cast<size_t>(frames); ++f) {
      const BodySample& sample = run.trajectory.frames[f].bodies[i];
      const Vec3 x = to_gltf_axes(sample.x);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(xs[3 * f + static_cast<size_t>(k)], static_cast<float>(x[k]));
      const std::array<double, 4> r = to_gltf_rotation(sample.q);
      double dot = 0.0;
      for (size_t k = 0; k < 4; ++k) dot += qs[4 * f + k] * r[k];
      const double sign = dot < 0 ? -1.0 : 1.0;
      for (size_t k = 0; k < 4; ++k) EXPECT_NEAR(qs[4 * f + k], sign * r[k], 1e-7) << "frame " << f;
      if (f > 0) {
        double step = 0.0;
        for (size_t k = 0; k < 4; ++k) step += qs[4 * f + k] * qs[4 * (f - 1) + k];
        EXPECT_GT(step, 0.0) << "body " << i << " frame " << f << ": slerp would take the long way";
        sign_flipped |= sample.q.dot(run.trajectory.frames[f - 1].bodies[i].q) < 0.0;
      }
    }
  }
  EXPECT_TRUE(sign_flipped) << "the test motion should cross a quaternion sign change";

  // One shared input: the keyframe times frame · frame_time.
  const std::vector<float> times = floats(model, animation.samplers[0].input, 1);
  ASSERT_EQ(times.size(), static_cast<size_t>(frames));
  for (size_t f = 0; f < times.size(); ++f) EXPECT_EQ(times[f], static_cast<float>(static_cast<double>(f) * dt));

  ASSERT_TRUE(model.asset.extras.Has("frame_rate"));
  EXPECT_DOUBLE_EQ(model.asset.extras.Get("frame_rate").GetNumberAsDouble(), 30.0);
  EXPECT_EQ(model.asset.extras.Get("frames").GetNumberAsInt(), frames);
}

// An importer plays the file at the right speed only if it can read the
// rate: a 24 fps run that starts at scene frame 5 (a resumed run) says so in
// the asset's extras and, identically, in the scene's (which Blender's
// importer turns into custom properties of its scene), and the key times
// times that rate are whole frames counted from first_frame.
TEST(GltfRecorder, CarriesItsFrameRateForImporters) {
  World world = test::make_test_world();
  world.settings.frame_time = 1.0 / 24.0;
  const World start = world;
  test::move_to_frame(world, start, 5);
  GltfRecorder recorder(world);
  for (int f = 6; f <= 12; ++f) {
    test::move_to_frame(world, start, f);
    recorder.add_frame(world);
  }
  const tinygltf::Model model = parse(recorder.glb());
  const tinygltf::Value& extras = model.asset.extras;
  ASSERT_TRUE(extras.IsObject());
  EXPECT_EQ(extras.Get("frame_rate").GetNumberAsDouble(), 24.0);
  EXPECT_EQ(extras.Get("frame_time").GetNumberAsDouble(), 1.0 / 24.0);
  EXPECT_EQ(extras.Get("first_frame").GetNumberAsInt(), 5);
  EXPECT_EQ(extras.Get("frames").GetNumberAsInt(), 8);
  ASSERT_EQ(model.scenes.size(), 1u);
  const tinygltf::Value& scene_extras = model.scenes[0].extras;
  ASSERT_TRUE(scene_extras.IsObject());
  for (const std::string key : {"frame_rate", "frame_time", "first_frame", "frames"}) {
    ASSERT_TRUE(scene_extras.Has(key)) << key;
    EXPECT_EQ(scene_extras.Get(key).GetNumberAsDouble(), extras.Get(key).GetNumberAsDouble()) << key;
  }
  ASSERT_EQ(model.animations.size(), 1u);
  const std::vector<float> times = floats(model, model.animations[0].samplers[0].input, 1);
  ASSERT_EQ(times.size(), 8u);
  for (size_t k = 0; k < times.size(); ++k) {
    EXPECT_NEAR(times[k] * extras.Get("frame_rate").GetNumberAsDouble(), 5.0 + static_cast<double>(k), 1e-5);
  }
}

TEST(GltfRecorder, WritesTheFileAtomically) {
  const std::filesystem::path dir = test::fresh_dir("gltf_write");
  const World world = test::make_test_world();
  const GltfRecorder recorder(world);
  Result<size_t> written = recorder.write(dir / "out.glb");
  ASSERT_TRUE(written.ok()) << written.error();
  EXPECT_EQ(written.value(), std::filesystem::file_size(dir / "out.glb"));
  EXPECT_EQ(written.value(), recorder.glb().size());
  size_t files = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++files;
  EXPECT_EQ(files, 1u);
}

// Runs the Khronos glTF validator (tools/gltf-validate) with --strict, so
// that warnings fail too (the test also demands no infos or hints), on `files`: returns its exit status and sets
// `output` to what it printed. Sets `skip` when node or the validator is absent.
int validate(const std::vector<std::filesystem::path>& files, std::string& output, std::string& skip) {
  const std::filesystem::path tool = std::filesystem::path(OBA_SOURCE_DIR) / "tools" / "gltf-validate";
  if (std::system("node --version > /dev/null 2>&1") != 0) {
    skip = "node is not installed (scripts/setup.sh installs it)";
    return -1;
  }
  if (!std::filesystem::exists(tool / "node_modules" / "gltf-validator")) {
    skip = "the glTF validator is not installed: run scripts/setup.sh (npm ci in tools/gltf-validate)";
    return -1;
  }
  std::string command = "node '" + (tool / "validate.mjs").string() + "' --strict";
  for (const std::filesystem::path& f : files) command += " '" + f.string() + "'";
  command += " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) {
    output = "cannot run " + command;
    return -1;
  }
  std::array<char, 4096> buffer;
  while (size_t n = std::fread(buffer.data(), 1, buffer.size(), pipe)) output.append(buffer.data(), n);
  const int raw = pclose(pipe);
  return WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
}

TEST(GltfRecorder, KhronosValidatorFindsNoIssueAtAll) {
  const std::filesystem::path dir = test::fresh_dir("gltf_validate");
  const RecordedRun run = record_run(40, dir);
  const std::filesystem::path animated = dir / "animated.glb";
  ASSERT_TRUE(write_file_atomically(animated, std::as_bytes(std::span(run.glb.data(), run.glb.size()))).ok());

  // Only static bodies: a file with no animation.
  World still = test::make_test_world();
  for (Body& b : still.bodies) b.kind = BodyKind::kStatic;
  const std::filesystem::path motionless = dir / "static.glb";
  ASSERT_TRUE(GltfRecorder(still).write(motionless).ok());

  // No bodies at all.
  World empty;
  const std::filesystem::path nothing = dir / "empty.glb";
  ASSERT_TRUE(GltfRecorder(empty).write(nothing).ok());

  // The control: the same animation with its interpolation misspelt (same
  // length, so the GLB stays well formed) must fail, or the check proves nothing.
  std::string bad = run.glb;
  const size_t at = bad.find("\"LINEAR\"");
  ASSERT_NE(at, std::string::npos);
  bad[at + 6] = 'X';
  const std::filesystem::path broken = dir / "broken.glb";
  ASSERT_TRUE(write_file_atomically(broken, std::as_bytes(std::span(bad.data(), bad.size()))).ok());

  std::string output, skip;
  const int status = validate({animated, motionless, nothing, broken}, output, skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  EXPECT_EQ(status, 1) << output;
  for (const std::filesystem::path& good : {animated, motionless, nothing}) {
    EXPECT_NE(output.find("validate: " + good.string() + ": 0 errors, 0 warnings, 0 infos, 0 hints"), std::string::npos)
        << good << "\n" << output;
  }
  EXPECT_NE(output.find("validate: " + broken.string() + ": "), std::string::npos) << output;
  EXPECT_EQ(output.find("validate: " + broken.string() + ": 0 errors, 0 warnings"), std::string::npos) << output;
}

}  // namespace
}  // namespace oba
