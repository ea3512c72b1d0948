#pragma once
// Initial configurations of spheres without overlaps (paper section 4.1, physics.md 6), of one radius
// or drawn from a size distribution (issue 17, docs/polydispersity.md).
//
// Method. Everything is built in reduced units (the reference diameter d = 2a = 1, a the number mean
// radius) and scaled by d at the end, so a configuration for radius a is exactly s times the one for
// a / s (the "scaled answer" tests).
//  0. Size distributions only: N radii drawn with the seed (size_distribution.hpp); with `count` the
//     box holds their total volume at phi exactly.
//  1. Random placement of N centres in the (base) box.
//  2. Overlaps removed by FIRE minimisation of the soft potential E = A (1 + cos(pi r / r_c)),
//     r < r_c = 1.01 (a_i + a_j) (1.01 d at equal radii), until every pair is at least a_i + a_j
//     apart. (The paper ramps A up during a minimisation; for FIRE, whose step adapts, scaling A is
//     the same as rescaling time, so A is held at 1 and the ramp would change nothing but the
//     iteration count.)
//  3. Paper construction only (`box` + `replicate` > 1): the base box (and its radii) is copied
//     replicate^3 times, then hard-sphere Monte Carlo moves (never bringing a pair closer than
//     a_i + a_j) decorrelate the copies, until the mean displacement reaches
//     `target_displacement_diameters` or `max_sweeps` is used up.
// Deterministic for a seed: std::mt19937_64 with hand-written uniform and normal deviates
// (uniform_random.hpp), a serial update order, and no thread-count dependence. A monodisperse request
// draws no radii, so its positions are those of the builder before size distributions existed.
#include <cstdint>
#include <string>
#include <vector>

#include "engine/config/size_distribution.hpp"
#include "engine/core/vec.hpp"

namespace froth {

// Random configurations are refused above this volume fraction: random close packing (~0.64) is
// the end, and the soft minimiser slows down sharply as it is approached.
inline constexpr double max_random_phi = 0.60;

struct ConfigurationRequest {
  double radius = 0.5;  // the reference radius a: the number mean of `sizes`
  SizeDistribution sizes;  // monodisperse: every sphere has `radius`
  double phi = 0;
  // Either `count` > 0 (a cubic box of volume count * v / phi; with a size distribution the drawn
  // radii's total volume / phi) ...
  int count = 0;
  // ... or a base cubic box of edge `box` (in diameters d, as in the paper's 10 x 10 x 10 with d = 1)
  // holding round(phi * box^3 / <v>) spheres (<v> the distribution's mean volume), copied `replicate`
  // times per side. With a size distribution the achieved phi differs from the requested one by the
  // rounding and by the spread of the drawn volumes.
  double box = 0;
  int replicate = 1;
  std::uint64_t seed = 1;
  // Monte Carlo randomisation after replication: stops at this mean displacement (in d) or after
  // max_sweeps sweeps, whichever comes first. Ignored without replication. Half a diameter takes
  // particles out of their first cages (twins in different copies then sit about 0.7 d apart); it
  // costs about 50 sweeps at phi = 0.3, while at phi = 0.5 the cap ends it near 0.47 d. The cap
  // also bounds the time hard spheres above freezing (0.494) get to nucleate crystals (measured:
  // crystalline fraction <= 0.001 after 2000 sweeps at 0.5 and 6000 at 0.55).
  double target_displacement_diameters = 0.5;
  int max_sweeps = 2000;
  // Iteration cap of the soft-potential minimiser (an error when reached).
  int max_minimiser_iterations = 200000;
};

struct InitialConfiguration {
  Positions positions;          // wrapped into [0, L)
  Vec3 box_lengths = Vec3::Zero();
  double radius = 0;            // the reference radius a
  std::vector<double> radii;    // per particle when drawn from a size distribution; empty: all `radius`
  double phi = 0;               // achieved: sum (4/3) pi a_i^3 / V (the base box count is rounded)
  std::uint64_t seed = 0;
  int base_count = 0;           // spheres in the base box (= N without replication)
  int replicate = 1;
  double min_centre_distance = 0;          // length units; >= 2a when monodisperse
  double min_surface_gap = 0;              // min over pairs of r - a_i - a_j, length units; >= 0
  double mean_displacement_diameters = 0;  // Monte Carlo randomisation, 0 without it
  int randomise_sweeps = 0;
  double acceptance = 0;        // of the Monte Carlo moves
  int minimiser_iterations = 0;
  double mean_q6 = 0;           // NaN when the box is too small to measure it (edge <= 3 d)
  double crystalline_fraction = 0;  // likewise
  double setup_seconds = 0;     // wall time of the build; not stored in files (they stay reproducible)
  // Set for files of a configuration cache: the configuration_cache_key the file answers; the cache
  // uses a file only if this key and its content checksum match (engine/scenes/initial_positions.cpp).
  std::string cache_key;
  // Read from the file: whether it carried a content checksum (files written before it did not) -
  // a file whose checksum does not match is refused on reading.
  bool checksum_verified = false;
};

// Throws std::invalid_argument for bad requests (naming the offending value and the limit) and
// std::runtime_error when the minimiser hits its iteration cap.
InitialConfiguration build_configuration(const ConfigurationRequest& request);

// What build_configuration will make of a request, without building it (case resolution records the
// count and box): the base box's sphere count and edge (in diameters d), and the radii drawn for it
// (in d; empty when monodisperse). Throws std::invalid_argument for a malformed request; the phi
// ceiling and the box-size limits are checked by the build only.
struct ConfigurationLayout {
  int base_count = 0;
  double base_edge = 0;
  std::vector<double> reduced_radii;
};
ConfigurationLayout configuration_layout(const ConfigurationRequest& request);
// The final box edge in length units (base edge x replicate x d).
double configuration_box_edge(const ConfigurationRequest& request);

// HDF5 file: dataset `positions` (N x 3 double), also linked as H5MD's `particles/all/position` next
// to `particles/all/box/edges` (3); for a size distribution also dataset `radii` (N), linked as
// H5MD's `particles/all/radius`, and attribute `min_surface_gap` (files of one radius are as they
// were before size distributions); root attributes `format` ("froth-configuration"),
// `format_version`, `box_lengths` (3), `radius`, `phi`, `seed`, `base_count`, `replicate`,
// `min_centre_distance`, `mean_displacement_diameters`, `randomise_sweeps`, `acceptance`,
// `minimiser_iterations`, `mean_q6`, `crystalline_fraction`. Written to a temporary name in the same
// folder and renamed, so readers never see half a file; no timestamps, so equal configurations give
// equal bytes. Also `content_checksum` (FNV-1a of positions, box and the parameters, verified by
// read_initial_configuration: a flipped bit is refused) and, for cache files, `cache_key`.
// Throws std::runtime_error on I/O failure.
void write_initial_configuration(const std::string& path, const InitialConfiguration& configuration);
InitialConfiguration read_initial_configuration(const std::string& path);

// A file-name-safe key naming everything that determines the result (and the builder version),
// e.g. "config-v1-a0.5-phi0.5-box10-rep4-seed1-disp0.5-sweeps2000"; a size distribution appends
// its parameters ("-lognormal-sd0.05"), so monodisperse keys are those from before distributions.
std::string configuration_cache_key(const ConfigurationRequest& request);

}  // namespace froth
