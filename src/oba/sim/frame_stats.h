// What one frame cost and found: the rows of the statistics CSV, whose
// columns follow the paper's Table 2 (close pairs, collisions, contacts, QPs,
// rollbacks) plus the time of each stage, the energies and the state hash
// (docs/outputs.md). Part of the public API: Simulation::step returns it.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace oba {

struct FrameStats {
  int frame = 0;                // the frame just finished, 1-based
  double time = 0.0;            // simulated time at its end, s
  double seconds = 0.0;         // wall-clock time of the whole frame
  int close_pairs = 0;
  int critical_vertices = 0;
  int collisions = 0;           // contacts with v⁻ < 0
  int contacts = 0;
  int qps = 0;                  // QPs solved by all stages
  int rollbacks = 0;
  int position_iterations = 0;
  double position_seconds = 0.0;      // wall clock of the stages, s
  double momentum_seconds = 0.0;
  double acceleration_seconds = 0.0;
  double kinetic_energy = 0.0;    // J, at the frame's end
  double potential_energy = 0.0;  // J, -m g·x summed
  int warnings = 0;             // recoveries (infeasible positions, non-finite state)
  int energy_limited = 0;       // groups of bodies whose velocities the energy guard scaled
  int rd_events = 0;            // collisions resolved by the hybrid's retroactive detection
  double rd_seconds = 0.0;      // wall-clock time of retroactive detection
  std::uint64_t state_hash = 0;  // of every body's state at the frame's end (world/state_hash.h), < 2^53
  int awake_bodies = 0;         // dynamic bodies not asleep at the frame's end
  int islands = 0;              // islands solved (the awake ones, after merges)

  static constexpr std::array<std::string_view, 22> kColumns = {
      "frame", "time", "seconds", "close_pairs", "critical_vertices", "collisions", "contacts", "qps",
      "rollbacks", "position_iterations", "position_seconds", "momentum_seconds", "acceleration_seconds",
      "kinetic_energy", "potential_energy", "warnings", "energy_limited", "rd_events", "rd_seconds",
      "state_hash", "awake_bodies", "islands"};

  std::array<double, kColumns.size()> values() const {
    return {static_cast<double>(frame), time, seconds, static_cast<double>(close_pairs),
            static_cast<double>(critical_vertices), static_cast<double>(collisions),
            static_cast<double>(contacts), static_cast<double>(qps), static_cast<double>(rollbacks),
            static_cast<double>(position_iterations), position_seconds, momentum_seconds,
            acceleration_seconds, kinetic_energy, potential_energy, static_cast<double>(warnings),
            static_cast<double>(energy_limited), static_cast<double>(rd_events), rd_seconds,
            static_cast<double>(state_hash), static_cast<double>(awake_bodies), static_cast<double>(islands)};
  }
};

}  // namespace oba
