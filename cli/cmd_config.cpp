#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "engine/case/particle_sizes.hpp"
#include "engine/config/configuration.hpp"

namespace froth::cli {
namespace {

struct ConfigOptions {
  ConfigurationRequest request;
  std::string radius = "0.5";  // a number or a size distribution, as particles.radius
  std::string out;
};

// --radius as particles.radius reads it (the same validation and resolved form).
void read_radius(const std::string& text, ConfigurationRequest& request) {
  Json value;
  try {
    value = Json::parse(text);
  } catch (const Json::parse_error&) {
    throw std::invalid_argument("--radius: must be a number or a JSON size distribution, got " + text);
  }
  try {
    const Json resolved = resolve_radius(value, "--radius");
    request.radius = reference_radius(resolved);
    request.sizes = size_distribution_from_resolved(resolved);
  } catch (const CaseError& e) {
    throw std::invalid_argument(e.what());
  }
}

void print_summary(const InitialConfiguration& c, const std::string& out) {
  const double d = 2 * c.radius;
  std::printf("wrote %s\n", out.c_str());
  std::printf("  spheres              %zu (base box %d, replicate %d)\n", c.positions.size(),
              c.base_count, c.replicate);
  std::printf("  box                  %.6g x %.6g x %.6g (%.6g d per side)\n", c.box_lengths.x(),
              c.box_lengths.y(), c.box_lengths.z(), c.box_lengths.x() / d);
  std::printf("  radius               %.6g%s\n", c.radius, c.radii.empty() ? "" : " (reference: the number mean)");
  if (!c.radii.empty()) {
    const RadiusStatistics r = radius_statistics(c.radii);
    std::printf("  radii                mean %.6g  sd %.6g (%.4g of the mean)  min %.6g  max %.6g\n", r.mean, r.sd,
                r.sd / r.mean, r.min, r.max);
  }
  std::printf("  phi                  %.6g\n", c.phi);
  std::printf("  min centre distance  %.9g (%.9g d)\n", c.min_centre_distance, c.min_centre_distance / d);
  if (!c.radii.empty()) std::printf("  min surface gap      %.9g (r - a_i - a_j)\n", c.min_surface_gap);
  std::printf("  minimiser iterations %d\n", c.minimiser_iterations);
  std::printf("  mean displacement    %.4g d over %d Monte Carlo sweeps (acceptance %.3g)\n",
              c.mean_displacement_diameters, c.randomise_sweeps, c.acceptance);
  std::printf("  mean q6              %.4f (FCC 0.5745; random about 1/sqrt(neighbours))\n", c.mean_q6);
  std::printf("  crystalline fraction %.4f\n", c.crystalline_fraction);
  std::printf("  seconds              %.3f\n", c.setup_seconds);
}

}  // namespace

Command add_config_command(CLI::App& parent) {
  auto options = std::make_shared<ConfigOptions>();
  Command command;
  CLI::App* app = parent.add_subcommand(
      "config",
      "Build an overlap-free random configuration of spheres, of one radius or drawn from a size\n"
      "distribution, and write it as HDF5. Spheres are placed at random, overlaps are removed by FIRE\n"
      "minimisation of the soft potential A (1 + cos(pi r / r_c)), r_c = 1.01 (a_i + a_j), and with\n"
      "--replicate the base box is copied per side and decorrelated by hard-sphere Monte Carlo moves\n"
      "(paper section 4.1).\n"
      "Examples:\n"
      "  froth config --phi 0.3 --box 10 --replicate 4 --seed 1 --out phi0.3.h5\n"
      "  froth config --phi 0.5 --count 4000 --radius 0.5 --out n4000.h5\n"
      "  froth config --phi 0.5 --count 1000 --radius '{\"distribution\": \"lognormal\", \"mean\": 0.5, \"sd\": 0.1}' --out ln.h5\n"
      "The file holds dataset `positions` (N x 3), for a distribution `radii` (N), and attributes\n"
      "box_lengths, radius, phi, seed, min_centre_distance, mean_q6, ...; use it as a case's\n"
      "`particles.from`.");
  auto& r = options->request;
  app->add_option("--phi", r.phi, "volume fraction N (4/3) pi a^3 / V, in (0, 0.6]")->required();
  auto* count = app->add_option("--count", r.count, "number of spheres in a cubic box of volume N v / phi");
  auto* box = app->add_option("--box", r.box, "base cubic box edge in diameters d (the paper: 10)");
  app->add_option("--replicate", r.replicate, "copies of the base box per side (the paper: 4)")
      ->needs(box)
      ->capture_default_str();
  count->excludes(box);
  app->add_option("--radius", options->radius,
                  "sphere radius a, or a size distribution as JSON, as particles.radius takes it (lognormal\n"
                  "mean/sd or bidisperse radii/number_fractions; docs/case-reference.md); lengths scale with a,\n"
                  "the number mean")
      ->capture_default_str();
  app->add_option("--seed", r.seed, "random seed (same seed, same positions bit for bit)")
      ->capture_default_str();
  app->add_option("--displacement", r.target_displacement_diameters,
                  "Monte Carlo stops at this mean displacement in d (with --replicate)")
      ->capture_default_str();
  app->add_option("--max-sweeps", r.max_sweeps, "Monte Carlo sweep cap (with --replicate)")
      ->capture_default_str();
  app->add_option("--max-iterations", r.max_minimiser_iterations, "soft minimiser iteration cap")
      ->capture_default_str();
  app->add_option("--out", options->out, "output HDF5 file (written atomically)")->required();
  command.app = app;
  command.run = [options] {
    InitialConfiguration configuration;
    try {
      read_radius(options->radius, options->request);
      configuration = build_configuration(options->request);
    } catch (const std::invalid_argument& e) {
      std::cerr << "froth config: " << e.what() << "\n";
      return exit_invalid_input;
    } catch (const std::exception& e) {
      std::cerr << "froth config: " << e.what() << "\n";
      return exit_failed;
    }
    try {
      write_initial_configuration(options->out, configuration);
    } catch (const std::exception& e) {
      std::cerr << "froth config: " << e.what() << "\n";
      return exit_failed;
    }
    print_summary(configuration, options->out);
    return exit_ok;
  };
  return command;
}

}  // namespace froth::cli
