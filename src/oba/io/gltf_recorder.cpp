#include "oba/io/gltf_recorder.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

#include "oba/io/atomic_file.h"
#include "oba/io/gltf_axes.h"

namespace oba {
namespace {

// Appends the binary chunk's data and describes it: bufferViews, accessors.
class BufferBuilder {
 public:
  explicit BufferBuilder(tinygltf::Model& model) : model_(model) {}

  // A bufferView holding `count` values of `T`, starting on a 4-byte boundary
  // as every accessor's component type requires.
  template <typename T>
  int add_view(const T* values, size_t count, int target) {
    data_.resize((data_.size() + 3) & ~size_t{3}, 0);
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = data_.size();
    view.byteLength = count * sizeof(T);
    view.target = target;
    const size_t start = data_.size();
    data_.resize(start + view.byteLength);
    if (count > 0) std::memcpy(data_.data() + start, values, view.byteLength);
    model_.bufferViews.push_back(view);
    return static_cast<int>(model_.bufferViews.size() - 1);
  }

  // An accessor over a whole bufferView of float vectors with `width`
  // components; with bounds when glTF requires them (POSITION, animation input).
  int add_float_accessor(const std::vector<float>& values, int type, int width, int target, bool bounds) {
    tinygltf::Accessor accessor;
    accessor.bufferView = add_view(values.data(), values.size(), target);
    accessor.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    accessor.type = type;
    accessor.count = values.size() / static_cast<size_t>(width);
    if (bounds) {
      accessor.minValues.assign(static_cast<size_t>(width), std::numeric_limits<double>::infinity());
      accessor.maxValues.assign(static_cast<size_t>(width), -std::numeric_limits<double>::infinity());
      for (size_t i = 0; i < values.size(); ++i) {
        const size_t c = i % static_cast<size_t>(width);
        accessor.minValues[c] = std::min(accessor.minValues[c], static_cast<double>(values[i]));
        accessor.maxValues[c] = std::max(accessor.maxValues[c], static_cast<double>(values[i]));
      }
    }
    return add_accessor(std::move(accessor));
  }

  // Triangle indices, 16-bit when they fit (half the size for small parts).
  int add_index_accessor(const std::vector<uint32_t>& indices, size_t vertex_count) {
    tinygltf::Accessor accessor;
    if (vertex_count <= std::numeric_limits<uint16_t>::max()) {
      const std::vector<uint16_t> narrow(indices.begin(), indices.end());
      accessor.bufferView = add_view(narrow.data(), narrow.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    } else {
      accessor.bufferView = add_view(indices.data(), indices.size(), TINYGLTF_TARGET_ELEMENT_ARRAY_BUFFER);
      accessor.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
    }
    accessor.type = TINYGLTF_TYPE_SCALAR;
    accessor.count = indices.size();
    return add_accessor(std::move(accessor));
  }

  // Hands the data to the model as its only buffer, stored in the GLB's BIN
  // chunk; none for a world without bodies (a buffer may not be empty).
  void finish() {
    if (data_.empty()) return;
    data_.resize((data_.size() + 3) & ~size_t{3}, 0);
    tinygltf::Buffer buffer;
    buffer.data = std::move(data_);
    model_.buffers.push_back(std::move(buffer));
  }

 private:
  int add_accessor(tinygltf::Accessor accessor) {
    model_.accessors.push_back(std::move(accessor));
    return static_cast<int>(model_.accessors.size() - 1);
  }

  tinygltf::Model& model_;
  std::vector<unsigned char> data_;
};

std::vector<float> to_floats(const std::vector<Vec3>& vectors) {
  std::vector<float> out;
  out.reserve(3 * vectors.size());
  for (const Vec3& v : vectors) {
    for (int i = 0; i < 3; ++i) out.push_back(static_cast<float>(v[i]));
  }
  return out;
}

TriangleMesh mesh_in_gltf_axes(TriangleMesh mesh) {
  for (Vec3& p : mesh.positions) p = to_gltf_axes(p);
  for (Vec3& n : mesh.normals) n = to_gltf_axes(n);
  return mesh;
}

}  // namespace

GltfRecorder::GltfRecorder(const World& world) : name_(world.name), frame_time_(world.settings.frame_time) {
  // Bodies of one shape and one colour share a mesh.
  std::map<std::tuple<int, double, double, double>, int> mesh_of;
  auto material_of = [this](const Vec3& color) {
    const auto it = std::find(colors_.begin(), colors_.end(), color);
    if (it != colors_.end()) return static_cast<int>(it - colors_.begin());
    colors_.push_back(color);
    return static_cast<int>(colors_.size() - 1);
  };
  const size_t reserve = static_cast<size_t>(std::max(world.settings.frames, 0)) + 1;
  frames_.reserve(reserve);
  nodes_.reserve(world.bodies.size());
  for (const Body& body : world.bodies) {
    const auto key = std::make_tuple(body.shape, body.color.x(), body.color.y(), body.color.z());
    auto [it, inserted] = mesh_of.try_emplace(key, static_cast<int>(meshes_.size()));
    if (inserted) {
      Mesh mesh;
      mesh.name = body.name;  // as Blender names the mesh of linked duplicates after the first
      const int material = material_of(body.color);
      for (const ConvexPart& part : world.shape_of(body).parts()) {
        mesh.primitives.push_back(Primitive{mesh_in_gltf_axes(part_mesh(part)), material});
      }
      meshes_.push_back(std::move(mesh));
    }
    Node node;
    node.name = body.name;
    node.mesh = it->second;
    node.animated = body.kind != BodyKind::kStatic;
    node.rest_translation = to_gltf_axes(body.x);
    node.rest_rotation = to_gltf_rotation(body.q.normalized());
    if (node.animated) {
      node.translations.reserve(3 * reserve);
      node.rotations.reserve(4 * reserve);
      record_pose(node, body);
    }
    nodes_.push_back(std::move(node));
  }
  frames_.push_back(world.frame);
}

void GltfRecorder::add_frame(const World& world) {
  assert(world.bodies.size() == nodes_.size());
  assert(world.frame > frames_.back());
  for (size_t i = 0; i < nodes_.size(); ++i) {
    if (nodes_[i].animated) record_pose(nodes_[i], world.bodies[i]);
  }
  frames_.push_back(world.frame);
}

void GltfRecorder::record_pose(Node& node, const Body& body) {
  const Vec3 x = to_gltf_axes(body.x);
  std::array<double, 4> r = to_gltf_rotation(body.q.normalized());
  // q and -q are the same rotation, but a LINEAR (slerp) sampler between q
  // and -q turns the long way round: keep each keyframe in the hemisphere of
  // the one before.
  if (!node.rotations.empty()) {
    const float* prev = node.rotations.data() + node.rotations.size() - 4;
    double dot = 0.0;
    for (int k = 0; k < 4; ++k) dot += prev[k] * r[static_cast<size_t>(k)];
    if (dot < 0.0) {
      for (double& c : r) c = -c;
    }
  }
  for (int k = 0; k < 3; ++k) node.translations.push_back(static_cast<float>(x[k]));
  for (double c : r) node.rotations.push_back(static_cast<float>(c));
}

std::string GltfRecorder::glb() const {
  tinygltf::Model model;
  model.asset.version = "2.0";
  model.asset.generator = "oba";
  // Players read the frame rate from here (the viewer) or from the keyframe
  // times. The scene carries it too: Blender turns scene extras into custom
  // properties of its scene, so a script there finds bpy.context.scene["frame_rate"].
  tinygltf::Value::Object extras;
  extras["frame_time"] = tinygltf::Value(frame_time_);
  extras["frame_rate"] = tinygltf::Value(1.0 / frame_time_);
  extras["first_frame"] = tinygltf::Value(frames_.front());
  extras["frames"] = tinygltf::Value(frame_count());
  extras["up_axis"] = tinygltf::Value(std::string("scene +z is glTF +y"));
  const tinygltf::Value extras_value(std::move(extras));
  model.asset.extras = extras_value;

  BufferBuilder buffer(model);
  for (const Vec3& color : colors_) {
    tinygltf::Material material;
    char name[32];
    std::snprintf(name, sizeof name, "color_%02x%02x%02x", static_cast<unsigned>(std::lround(255 * color.x())),
                  static_cast<unsigned>(std::lround(255 * color.y())),
                  static_cast<unsigned>(std::lround(255 * color.z())));
    material.name = name;
    material.pbrMetallicRoughness.baseColorFactor = {color.x(), color.y(), color.z(), 1.0};
    // Wood, stone and plastic rather than metal.
    material.pbrMetallicRoughness.metallicFactor = 0.0;
    material.pbrMetallicRoughness.roughnessFactor = 0.6;
    model.materials.push_back(std::move(material));
  }

  for (const Mesh& mesh : meshes_) {
    tinygltf::Mesh gltf_mesh;
    gltf_mesh.name = mesh.name;
    for (const Primitive& p : mesh.primitives) {
      tinygltf::Primitive primitive;
      primitive.attributes["POSITION"] = buffer.add_float_accessor(
          to_floats(p.mesh.positions), TINYGLTF_TYPE_VEC3, 3, TINYGLTF_TARGET_ARRAY_BUFFER, true);
      primitive.attributes["NORMAL"] = buffer.add_float_accessor(to_floats(p.mesh.normals), TINYGLTF_TYPE_VEC3, 3,
                                                                 TINYGLTF_TARGET_ARRAY_BUFFER, false);
      primitive.indices = buffer.add_index_accessor(p.mesh.indices, p.mesh.positions.size());
      primitive.material = p.material;
      primitive.mode = TINYGLTF_MODE_TRIANGLES;
      gltf_mesh.primitives.push_back(std::move(primitive));
    }
    model.meshes.push_back(std::move(gltf_mesh));
  }

  tinygltf::Scene scene;
  scene.name = name_;
  scene.extras = extras_value;
  for (const Node& node : nodes_) {
    tinygltf::Node gltf_node;
    gltf_node.name = node.name;
    gltf_node.mesh = node.mesh;
    gltf_node.translation.assign(node.rest_translation.data(), node.rest_translation.data() + 3);
    gltf_node.rotation.assign(node.rest_rotation.begin(), node.rest_rotation.end());
    scene.nodes.push_back(static_cast<int>(model.nodes.size()));
    model.nodes.push_back(std::move(gltf_node));
  }
  model.scenes.push_back(std::move(scene));
  model.defaultScene = 0;

  const bool any_animated = std::any_of(nodes_.begin(), nodes_.end(), [](const Node& n) { return n.animated; });
  if (any_animated) {
    std::vector<float> times;
    times.reserve(frames_.size());
    for (int f : frames_) times.push_back(static_cast<float>(f * frame_time_));
    tinygltf::Animation animation;
    animation.name = name_.empty() ? std::string("oba run") : name_;
    const int input = buffer.add_float_accessor(times, TINYGLTF_TYPE_SCALAR, 1, 0, true);
    auto add_channel = [&](int node, const char* path, const std::vector<float>& values, int type, int width) {
      tinygltf::AnimationSampler sampler;
      sampler.input = input;
      sampler.output = buffer.add_float_accessor(values, type, width, 0, false);
      sampler.interpolation = "LINEAR";
      animation.samplers.push_back(std::move(sampler));
      tinygltf::AnimationChannel channel;
      channel.sampler = static_cast<int>(animation.samplers.size() - 1);
      channel.target_node = node;
      channel.target_path = path;
      animation.channels.push_back(std::move(channel));
    };
    for (size_t i = 0; i < nodes_.size(); ++i) {
      if (!nodes_[i].animated) continue;
      add_channel(static_cast<int>(i), "translation", nodes_[i].translations, TINYGLTF_TYPE_VEC3, 3);
      add_channel(static_cast<int>(i), "rotation", nodes_[i].rotations, TINYGLTF_TYPE_VEC4, 4);
    }
    model.animations.push_back(std::move(animation));
  }
  buffer.finish();

  std::ostringstream out;
  tinygltf::TinyGLTF writer;
  writer.WriteGltfSceneToStream(&model, out, /*prettyPrint=*/false, /*writeBinary=*/true);
  return std::move(out).str();  // no copy of what may be a hundred megabytes
}

Result<size_t> GltfRecorder::write(const std::filesystem::path& path) const {
  const std::string bytes = glb();
  return write_file_atomically(path, std::as_bytes(std::span(bytes.data(), bytes.size())));
}

}  // namespace oba
