#pragma once
// A froth trajectory as a LAMMPS text dump (the `dump custom` format that OVITO, VMD and LAMMPS'
// read_dump/rerun open), one block per frame:
//   ITEM: TIMESTEP / ITEM: NUMBER OF ATOMS / ITEM: BOX BOUNDS xy xz yz pp pp pp / ITEM: ATOMS ...
// The box is the triclinic cell of the Lees-Edwards image lattice: origin 0, edges Lx, Ly, Lz and
// xy tilt = the frame's box/edges tilt (the offset flipped into [-Lx/2, Lx/2), as LAMMPS'
// `fix deform ... flip yes` keeps it); xz = yz = 0. Positions are moved by whole Lx into that cell
// (x - tilt y / Ly in [0, Lx)), the same point of the periodic system.
// Columns: id type x y z radius, then vx vy vz when the file has velocities, the nine
// stress_xx stress_xy ... stress_zz (Sigma_ij of /observables/particle_stress, row-major) when it has
// them, then one column per per-particle observable (q6, g_eta ... in name order).
// id = particle index + 1, type = species + 1. Values are printed with 9 significant digits, which
// holds the file's float32 positions exactly.
#include <ostream>
#include <string>
#include <vector>

#include "engine/io/trajectory_reader.hpp"

namespace froth {

// The ATOMS column names for this trajectory, in order.
std::vector<std::string> lammps_dump_columns(const TrajectoryLayout& layout);

// Writes every frame; throws std::runtime_error for a trajectory without a periodic box.
void write_lammps_dump(const TrajectoryReader& trajectory, std::ostream& out);

}  // namespace froth
