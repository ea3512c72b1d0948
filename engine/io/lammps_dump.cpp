#include "engine/io/lammps_dump.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace froth {

namespace {

constexpr const char* stress_components[9] = {"xx", "xy", "xz", "yx", "yy", "yz", "zx", "zy", "zz"};

// %.9g: nine significant digits round-trip every float32 (the file's positions and velocities).
void put(std::ostream& out, double value) {
  char text[32];
  std::snprintf(text, sizeof text, " %.9g", value);
  out << text;
}

// x moved by whole box lengths so that x - tilt y / Ly lies in [0, Lx): inside the tilted cell.
double into_tilted_cell(double x, double y, const TrajectoryFrameData& frame) {
  const double lx = frame.lengths[0];
  const double shear = frame.tilt * y / frame.lengths[1];
  const double fractional = x - shear;
  double wrapped = fractional - lx * std::floor(fractional / lx);
  if (wrapped >= lx) wrapped -= lx;  // floor rounding at the upper edge
  return wrapped + shear;
}

void write_box(const TrajectoryFrameData& frame, std::ostream& out) {
  const double xy = frame.tilt;
  // LAMMPS' bounding box of the tilted cell (xz = yz = 0): x from min(0, xy) to Lx + max(0, xy).
  out << "ITEM: BOX BOUNDS xy xz yz pp pp pp\n";
  put(out, std::min(0.0, xy));
  put(out, frame.lengths[0] + std::max(0.0, xy));
  put(out, xy);
  out << "\n";
  for (int axis = 1; axis < 3; ++axis) {
    put(out, 0.0);
    put(out, frame.lengths[static_cast<std::size_t>(axis)]);
    put(out, 0.0);
    out << "\n";
  }
}

}  // namespace

std::vector<std::string> lammps_dump_columns(const TrajectoryLayout& layout) {
  std::vector<std::string> columns{"id", "type", "x", "y", "z", "radius"};
  if (layout.has_velocity) columns.insert(columns.end(), {"vx", "vy", "vz"});
  if (layout.has_particle_stress)
    for (const char* component : stress_components) columns.push_back(std::string("stress_") + component);
  columns.insert(columns.end(), layout.particle_observables.begin(), layout.particle_observables.end());
  return columns;
}

void write_lammps_dump(const TrajectoryReader& trajectory, std::ostream& out) {
  const TrajectoryLayout& layout = trajectory.layout();
  if (!layout.periodic)
    throw std::runtime_error("'" + trajectory.path() +
                             "' has an open box (a squeeze run?): a LAMMPS dump needs a periodic cell");
  std::string header = "ITEM: ATOMS";
  for (const std::string& column : lammps_dump_columns(layout)) header += " " + column;
  for (std::size_t index = 0; index < layout.frames; ++index) {
    const TrajectoryFrameData frame = trajectory.frame(index);
    out << "ITEM: TIMESTEP\n" << frame.step << "\nITEM: NUMBER OF ATOMS\n" << layout.particles << "\n";
    write_box(frame, out);
    out << header << "\n";
    for (std::size_t i = 0; i < layout.particles; ++i) {
      const double* r = &frame.position[3 * i];
      out << i + 1 << " " << trajectory.species()[i] + 1;
      put(out, into_tilted_cell(r[0], r[1], frame));
      put(out, r[1]);
      put(out, r[2]);
      put(out, trajectory.radius()[i]);
      if (layout.has_velocity)
        for (int k = 0; k < 3; ++k) put(out, frame.velocity[3 * i + static_cast<std::size_t>(k)]);
      if (layout.has_particle_stress)
        for (int k = 0; k < 9; ++k) put(out, frame.particle_stress[9 * i + static_cast<std::size_t>(k)]);
      for (const std::vector<double>& field : frame.particle_observables) put(out, field[i]);
      out << "\n";
    }
  }
}

}  // namespace froth
