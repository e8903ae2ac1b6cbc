// Records a run as a glTF 2.0 binary (.glb) that Blender and three.js open.
//
// The file holds one node per body, named after it, whose mesh is the body's
// shape in body coordinates (origin at the centre of mass): one primitive per
// convex part, so a compound imports as one object; polyhedra flat shaded,
// spheres as UV spheres; the body's colour as a PBR material. The node's
// transform is the body's pose at the first recorded frame, and one animation
// moves every dynamic and animated body through every recorded frame with
// LINEAR translation and rotation samplers at time = frame · frame_time.
// Static bodies have no channels. Bodies with the same shape and colour share
// one mesh (an hourglass's thousand spheres cost one). Axes follow glTF (y up),
// see gltf_axes.h; the asset's extras give the frame rate. docs/outputs.md
// describes the file.
#pragma once

#include <array>
#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include "oba/io/triangle_mesh.h"
#include "oba/util/result.h"
#include "oba/world/world.h"

namespace oba {

class GltfRecorder {
 public:
  // Builds the meshes and records the world's current frame as the first
  // keyframe. Room for `settings.frames` more is reserved.
  explicit GltfRecorder(const World& world);

  // Records the pose of every body. Frames must be added in increasing order
  // of World::frame (the animation's times must increase), with the bodies
  // the recorder was built with.
  void add_frame(const World& world);

  int frame_count() const { return static_cast<int>(frames_.size()); }

  // The bytes of the whole .glb file for the frames recorded so far.
  std::string glb() const;

  // Writes glb() to `path` atomically (write_file_atomically), so it can be
  // called again as the run goes on. Returns the number of bytes written.
  Result<size_t> write(const std::filesystem::path& path) const;

 private:
  struct Primitive {
    TriangleMesh mesh;  // in glTF axes
    int material = 0;
  };
  struct Mesh {
    std::string name;
    std::vector<Primitive> primitives;
  };
  struct Node {
    std::string name;
    int mesh = 0;
    bool animated = false;  // has channels (not a static body)
    // The node's own transform: the first frame's pose, in double precision
    // so that a static body stands exactly where the scene put it.
    Vec3 rest_translation = Vec3::Zero();
    std::array<double, 4> rest_rotation = {0, 0, 0, 1};
    // Animated nodes: the keyframes, glTF axes.
    std::vector<float> translations;  // three per frame
    std::vector<float> rotations;     // four per frame (x, y, z, w), signs continuous
  };

  void record_pose(Node& node, const Body& body);

  std::string name_;
  double frame_time_ = 0.0;
  std::vector<Vec3> colors_;  // one material each
  std::vector<Mesh> meshes_;
  std::vector<Node> nodes_;   // one per body, in World order
  std::vector<int> frames_;   // World::frame of each keyframe
};

}  // namespace oba
