#include "oba/io/run_outputs.h"

#include <charconv>
#include <system_error>

#include "oba/io/csv.h"
#include "oba/io/stats_reader.h"
#include "oba/io/trajectory_reader.h"

namespace oba {
namespace {

namespace fs = std::filesystem;

constexpr const char* kGlbFile = "animation.glb";
constexpr const char* kTrajectoryFile = "trajectory.csv";
constexpr const char* kStatsFile = "stats.csv";
constexpr const char* kContactsFile = "contacts.csv";
constexpr std::string_view kContactsHeader = "frame,body_a,body_b,px,py,pz,nx,ny,nz\n";

// contacts.csv (docs/outputs.md): frame,body_a,body_b,px,py,pz,nx,ny,nz in
// scene axes, bodies by name.
void append_contact_rows(std::string& text, const World& world, std::span<const collision::Contact> contacts) {
  for (const collision::Contact& c : contacts) {
    csv::append_integer(text, world.frame);
    for (int body : {c.body_a, c.body_b}) {
      text += ',';
      csv::append_field(text, world.bodies[static_cast<size_t>(body)].name);
    }
    for (const Vec3* v : {&c.point, &c.n}) {
      for (int k = 0; k < 3; ++k) {
        text += ',';
        csv::append_number(text, (*v)[k]);
      }
    }
    text += '\n';
  }
}

// An earlier run's contacts.csv, its header and the rows of frames up to
// `last`: the rows are in frame order, so the first of a later frame (or an
// unfinished line, as a kill leaves it) ends them.
Result<std::string> contact_rows_up_to(const fs::path& path, int last) {
  Result<std::string> read = csv::read_file(path);
  if (!read.ok()) return Error{read.error()};
  std::string text = std::move(read).value();
  if (!text.starts_with(kContactsHeader)) return Error{"the first line is not the header of contacts.csv"};
  size_t pos = kContactsHeader.size();
  for (size_t end; pos < text.size() && (end = text.find('\n', pos)) != std::string::npos; pos = end + 1) {
    int frame = 0;
    const auto [stop, ec] = std::from_chars(text.data() + pos, text.data() + end, frame);
    if (ec != std::errc{} || stop == text.data() + end || *stop != ',')
      return Error{"a row without its frame number: " + text.substr(pos, end - pos)};
    if (frame > last) break;
  }
  text.resize(pos);
  return text;
}

Result<bool> make_dir(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return Error{dir.string() + ": " + ec.message()};
  return true;
}

// Puts one frame of an earlier run's trajectory into `world`.
void set_frame(World& world, const TrajectoryFrame& tf) {
  world.frame = tf.frame;
  world.time = tf.time;
  for (size_t i = 0; i < world.bodies.size(); ++i) {
    Body& b = world.bodies[i];
    const BodySample& x = tf.bodies[i];
    b.x = x.x;
    b.q = x.q;
    b.p = x.p;
    b.l = x.l;
    if (!b.is_dynamic()) {
      b.kinematic_v = x.v;
      b.kinematic_omega = x.omega;
    }
  }
}

}  // namespace

Result<RunOutputs> RunOutputs::create(const fs::path& dir, const World& world,
                                      std::span<const std::string_view> stats_columns, bool contacts) {
  if (auto r = make_dir(dir); !r.ok()) return Error{r.error()};
  GltfRecorder recorder(world);
  auto trajectory = TrajectoryWriter::create(dir / kTrajectoryFile, world);
  if (!trajectory.ok()) return Error{"trajectory: " + trajectory.error()};
  auto stats = StatsWriter::create(dir / kStatsFile, stats_columns);
  if (!stats.ok()) return Error{"statistics: " + stats.error()};
  RunOutputs out(dir, std::move(recorder), std::move(trajectory).value(), std::move(stats).value());
  if (auto r = out.trajectory_.write_frame(world); !r.ok()) return Error{"trajectory: " + r.error()};
  if (auto r = out.start_contacts(contacts ? std::optional(std::string(kContactsHeader)) : std::nullopt,
                                   dir / kContactsFile);
      !r.ok())
    return Error{r.error()};
  return out;
}

Result<RunOutputs> RunOutputs::resume(const fs::path& dir, const Checkpoint& checkpoint, World& world,
                                      std::span<const std::string_view> stats_columns) {
  Result<Trajectory> old_trajectory = read_trajectory(dir / kTrajectoryFile);
  if (!old_trajectory.ok()) return Error{"trajectory.csv: " + old_trajectory.error()};
  Result<StatsTable> old_stats = read_stats(dir / kStatsFile);
  if (!old_stats.ok()) return Error{"stats.csv: " + old_stats.error()};
  const Trajectory& t = old_trajectory.value();
  const StatsTable& s = old_stats.value();
  const size_t frames = static_cast<size_t>(checkpoint.frame);
  if (t.frames.size() < frames + 1 || s.rows.size() < frames)
    return Error{"the outputs end before the checkpoint's frame " + std::to_string(checkpoint.frame)};

  GltfRecorder recorder(world);
  const fs::path trajectory_tmp = dir / "trajectory.csv.resume";
  const fs::path stats_tmp = dir / "stats.csv.resume";
  auto trajectory = TrajectoryWriter::create(trajectory_tmp, world);
  if (!trajectory.ok()) return Error{"trajectory: " + trajectory.error()};
  auto stats = StatsWriter::create(stats_tmp, stats_columns);
  if (!stats.ok()) return Error{"statistics: " + stats.error()};
  RunOutputs out(dir, std::move(recorder), std::move(trajectory).value(), std::move(stats).value());
  if (auto r = out.trajectory_.write_frame(world); !r.ok()) return Error{"trajectory: " + r.error()};
  for (size_t f = 1; f <= frames; ++f) {
    if (t.frames[f].bodies.size() != world.bodies.size()) return Error{"trajectory.csv is of another scene"};
    set_frame(world, t.frames[f]);
    if (auto r = out.trajectory_.write_frame(world); !r.ok()) return Error{"trajectory: " + r.error()};
    if (auto r = out.stats_.write_row(s.rows[f - 1]); !r.ok()) return Error{"statistics: " + r.error()};
    out.recorder_.add_frame(world);
  }
  std::optional<std::string> contact_rows;
  if (checkpoint.contacts) {
    Result<std::string> rows = contact_rows_up_to(dir / kContactsFile, checkpoint.frame);
    if (!rows.ok()) return Error{"contacts.csv: " + rows.error()};
    contact_rows = std::move(rows).value();
  }
  const fs::path contacts_tmp = dir / "contacts.csv.resume";
  if (auto r = out.start_contacts(contact_rows, contacts_tmp); !r.ok()) return Error{r.error()};
  std::error_code ec;
  fs::rename(trajectory_tmp, dir / kTrajectoryFile, ec);
  if (!ec) fs::rename(stats_tmp, dir / kStatsFile, ec);
  if (!ec && checkpoint.contacts) fs::rename(contacts_tmp, dir / kContactsFile, ec);
  if (ec) return Error{ec.message()};
  return out;
}

Result<bool> RunOutputs::start_contacts(const std::optional<std::string>& text, const fs::path& path) {
  if (!text) {
    const fs::path stale = dir_ / kContactsFile;
    std::error_code ec;
    fs::remove(stale, ec);
    if (ec) return Error{"contacts: " + stale.string() + ": " + ec.message()};
    return true;
  }
  auto f = StreamFile::create(path);
  if (!f.ok()) return Error{"contacts: " + f.error()};
  contacts_.emplace(std::move(f).value());
  if (auto r = contacts_->append(*text); !r.ok()) return Error{"contacts: " + r.error()};
  return true;
}

Result<bool> RunOutputs::add_frame(const World& world, std::span<const double> stats,
                                   std::span<const collision::Contact> contacts) {
  recorder_.add_frame(world);
  if (auto r = trajectory_.write_frame(world); !r.ok()) return Error{"trajectory: " + r.error()};
  if (auto r = stats_.write_row(stats); !r.ok()) return Error{"statistics: " + r.error()};
  if (contacts_) {
    contact_text_.clear();
    append_contact_rows(contact_text_, world, contacts);
    if (auto r = contacts_->append(contact_text_); !r.ok()) return Error{"contacts: " + r.error()};
  }
  return true;
}

Result<size_t> RunOutputs::write_glb() const {
  const fs::path glb = dir_ / kGlbFile;
  auto r = recorder_.write(glb);
  if (!r.ok()) return Error{glb.string() + ": " + r.error()};
  return r;
}

std::vector<std::string> RunOutputs::file_names() const {
  std::vector<std::string> names = {kGlbFile, kTrajectoryFile, kStatsFile};
  if (contacts_) names.emplace_back(kContactsFile);
  return names;
}

}  // namespace oba
