#pragma once
// The XDMF 3 sidecar of a trajectory (trajectory.xdmf next to trajectory.h5md), which ParaView and
// VisIt open: it points into the H5MD file's datasets, copying nothing but the box corners.
//   Domain / Grid "trajectory" (Temporal collection), one child per frame:
//     Grid "frame K" (Spatial collection, Time = the frame's time)
//       Grid "particles": Polyvertex of N points at particles/all/position (frame K, a hyperslab),
//         attributes on the points: radius, species, velocity (Vector), stress (Tensor, Sigma_ij
//         of /observables/particle_stress) and every per-particle observable (q6, g_eta ...)
//       Grid "box": one Hexahedron, the frame's sheared cell (origin 0, edges Lx, Ly, Lz, xy tilt)
// Positions are as stored, wrapped into [0, Lx) x [0, Ly) x [0, Lz): a valid cell of the same
// periodic system as the drawn sheared one, which shows the Lees-Edwards offset.
#include <string>

#include "engine/io/trajectory_reader.hpp"

namespace froth {

// trajectory.h5md -> trajectory.xdmf (the extension replaced).
std::string xdmf_sidecar_path(const std::string& trajectory_path);

// The sidecar's XML for `trajectory` (file references relative to the sidecar's folder).
std::string xdmf_document(const TrajectoryReader& trajectory);

// Writes xdmf_sidecar_path(path) atomically and returns that path.
std::string write_xdmf_sidecar(const std::string& trajectory_path);

}  // namespace froth
