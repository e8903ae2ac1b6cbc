#include "oba/io/trajectory_writer.h"

#include "oba/io/csv.h"

namespace oba {
namespace {

void append_vec(std::string& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) {
    out.push_back(',');
    csv::append_number(out, v[i]);
  }
}

}  // namespace

Result<TrajectoryWriter> TrajectoryWriter::create(const std::filesystem::path& path, const World& world) {
  Result<StreamFile> file = StreamFile::create(path);
  if (!file) return Error{file.error()};
  std::string header(kTrajectoryMagic);
  header += " version=" + std::to_string(kTrajectoryVersion) + " bodies=" + std::to_string(world.bodies.size()) +
            "\n";
  for (size_t i = 0; i < kTrajectoryColumns.size(); ++i) {
    if (i > 0) header.push_back(',');
    header.append(kTrajectoryColumns[i]);
  }
  header.push_back('\n');
  if (Result<size_t> written = file.value().append(header); !written) return Error{written.error()};
  return TrajectoryWriter(std::move(file).value(), world.bodies.size());
}

Result<size_t> TrajectoryWriter::write_frame(const World& world) {
  if (world.bodies.size() != body_count_) {
    return Error{file_.path().string() + ": the trajectory has " + std::to_string(body_count_) +
                 " bodies, the world " + std::to_string(world.bodies.size())};
  }
  text_.clear();
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    const Body& b = world.bodies[i];
    csv::append_integer(text_, world.frame);
    text_.push_back(',');
    csv::append_number(text_, world.time);
    text_.push_back(',');
    csv::append_integer(text_, static_cast<long long>(i));
    text_.push_back(',');
    csv::append_field(text_, b.name);
    append_vec(text_, b.x);
    for (double c : {b.q.w(), b.q.x(), b.q.y(), b.q.z()}) {
      text_.push_back(',');
      csv::append_number(text_, c);
    }
    append_vec(text_, b.velocity());
    append_vec(text_, b.angular_velocity());
    append_vec(text_, b.p);
    append_vec(text_, b.l);
    text_.push_back('\n');
  }
  return file_.append(text_);
}

}  // namespace oba
