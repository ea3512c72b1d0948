#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>

#include "cli/commands.hpp"
#include "engine/config/configuration.hpp"

namespace froth::cli {
namespace {

struct ConfigOptions {
  ConfigurationRequest request;
  std::string out;
};

void print_summary(const InitialConfiguration& c, const std::string& out) {
  const double d = 2 * c.radius;
  std::printf("wrote %s\n", out.c_str());
  std::printf("  spheres              %zu (base box %d, replicate %d)\n", c.positions.size(),
              c.base_count, c.replicate);
  std::printf("  box                  %.6g x %.6g x %.6g (%.6g d per side)\n", c.box_lengths.x(),
              c.box_lengths.y(), c.box_lengths.z(), c.box_lengths.x() / d);
  std::printf("  radius               %.6g\n", c.radius);
  std::printf("  phi                  %.6g\n", c.phi);
  std::printf("  min centre distance  %.9g (%.9g d)\n", c.min_centre_distance, c.min_centre_distance / d);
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
      "Build an overlap-free random configuration of monodisperse spheres and write it as HDF5.\n"
      "Spheres are placed at random, overlaps are removed by FIRE minimisation of the soft\n"
      "potential A (1 + cos(pi r / r_c)), r_c = 1.01 d, and with --replicate the base box is copied\n"
      "per side and decorrelated by hard-sphere Monte Carlo moves (paper section 4.1).\n"
      "Examples:\n"
      "  froth config --phi 0.3 --box 10 --replicate 4 --seed 1 --out phi0.3.h5\n"
      "  froth config --phi 0.5 --count 4000 --radius 0.5 --out n4000.h5\n"
      "The file holds dataset `positions` (N x 3) and attributes box_lengths, radius, phi, seed,\n"
      "min_centre_distance, mean_q6, ...; use it as a case's `particles.from`.");
  auto& r = options->request;
  app->add_option("--phi", r.phi, "volume fraction N (4/3) pi a^3 / V, in (0, 0.6]")->required();
  auto* count = app->add_option("--count", r.count, "number of spheres in a cubic box of volume N v / phi");
  auto* box = app->add_option("--box", r.box, "base cubic box edge in diameters d (the paper: 10)");
  app->add_option("--replicate", r.replicate, "copies of the base box per side (the paper: 4)")
      ->needs(box)
      ->capture_default_str();
  count->excludes(box);
  app->add_option("--radius", r.radius, "sphere radius a; lengths scale with it")->capture_default_str();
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
