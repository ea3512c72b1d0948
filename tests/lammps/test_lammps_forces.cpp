// froth against stock LAMMPS (Debian `lammps`, physics.md 12) on one fixed configuration: 190
// spheres at phi 0.3 plus a dense cluster of 8 straddling the Lees-Edwards boundary at a nonzero
// shift (gaps from overlap to h_cut, one overlapping pair), radius 0.6, mu 1.4, gdot 0.7.
// Model: sphere `lammps` (LAMMPS pair lubricate, flaglog 1, flagfld 1, flagVF 1; inner cutoff the
// centre distance 2a + h_min) and the repulsion (yukawa/colloid, cut at centre distance 2a + range).
// Deterministic single evaluations, no statistics:
//  1. forces, torques and the virial at imposed disturbance velocities and spins (froth's `inertial`
//     evaluation, run with dt = 0) against LAMMPS's forces, torques and pressure at step 0;
//  2. froth's inertialess solve (euler, tolerance 1e-12) fed to LAMMPS as velocities: LAMMPS's total
//     force on every particle must vanish (force balance under LAMMPS's own force law) and its
//     pressure must equal the stress froth measured at the solve.
// LAMMPS quirks handled (physics.md 12): `newton off` (its global pressure is wrong with newton on);
// pair lubricate measures spins against -gdot L_y / 2 (so omega = W' - gdot L_y / 2 e_z is given);
// fix deform sets the box rate only over a run of at least one step, so the input runs one step
// without an integrator and step 0 is read. LAMMPS's virial has P = -Sigma.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "engine/case/case.hpp"
#include "engine/dynamics/dynamics.hpp"
#include "tests/common/run_froth.hpp"

using namespace froth;
namespace fs = std::filesystem;

namespace {

constexpr double radius = 0.6, viscosity = 1.4, shear_rate = 0.7, strain = 0.9;
constexpr double h_min = 0.01 * radius, h_cut = 0.45 * radius;
constexpr double strength = 50.0, kappa = 100.0 / (2 * radius), range = 0.12 * radius;
constexpr double tolerance = 1e-8;

std::string lammps_binary() { return FROTH_LAMMPS; }

// Uniform in [0, 1) from the raw 64-bit stream (the standard fixes mt19937_64's output, not the
// distributions').
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

struct Setup {
  Vec3 lengths;
  Positions positions;  // unwrapped; Dynamics wraps them
};

// Random sequential addition at phi 0.3 around a cluster of 8 at y = 0 (corners of a perturbed cube,
// half of them across the Lees-Edwards boundary).
Setup configuration(const LeesEdwardsBox& box) {
  Setup s;
  s.lengths = box.lengths();
  std::mt19937_64 g(20261216);
  const double d = 2 * radius;
  const Vec3 centre(0.31 * s.lengths.x(), 0.0, 0.47 * s.lengths.z());
  const double gaps[] = {0.003, 0.02, -0.02, 0.1, 0.006, 0.3, 0.04, 0.012};  // in a, along the edges
  int k = 0;
  for (int ix = 0; ix < 2; ++ix)
    for (int iy = 0; iy < 2; ++iy)
      for (int iz = 0; iz < 2; ++iz) {
        const double edge = d + gaps[k++] * radius;
        s.positions.push_back(centre + 0.5 * edge * Vec3(2 * ix - 1, 2 * iy - 1, 2 * iz - 1) +
                              0.001 * radius * Vec3(uniform(g), uniform(g), uniform(g)));
      }
  const int total = 198;
  while (static_cast<int>(s.positions.size()) < total) {
    const Vec3 p(uniform(g) * s.lengths.x(), uniform(g) * s.lengths.y(), uniform(g) * s.lengths.z());
    bool free = true;
    for (const Vec3& q : s.positions)
      if (box.minimum_image(p - q).norm() < d * 1.0005) {
        free = false;
        break;
      }
    if (free) s.positions.push_back(p);
  }
  return s;
}

Case lammps_model_case(const Setup& s, const std::string& integrator) {
  Json positions = Json::array();
  for (const Vec3& p : s.positions) positions.push_back({p.x(), p.y(), p.z()});
  return load_case({{"scene", "shear"},
                    {"particles", {{"kind", "sphere"}, {"radius", radius}, {"positions", positions},
                                   {"box", {s.lengths.x(), s.lengths.y(), s.lengths.z()}}}},
                    {"model", {{"lubrication", "lammps"}, {"far_field", "rigid"}, {"h_min", h_min},
                               {"h_cut", h_cut}, {"gap_floor", "always"}, {"lj", nullptr}, {"elastic", nullptr},
                               {"repulsion", {{"strength", strength}, {"kappa", kappa}, {"range", range}}}}},
                    {"flow", {{"viscosity", viscosity}, {"shear_rate", shear_rate}}},
                    {"run", {{"integrator", integrator}, {"dt", 1e-3}, {"strain", 0.01},
                             {"max_overlap_distance", 0.0}}},
                    {"solver", {{"tolerance", 1e-12}, {"max_iterations", 20000}}}});
}

LeesEdwardsBox sheared_box(const Vec3& lengths) {
  LeesEdwardsBox box(lengths, shear_rate);
  box.set_strain(strain);
  return box;
}

struct Evaluation {
  Positions positions, velocities, spins;  // wrapped positions; disturbance U', W'
  Positions forces, torques;               // froth's (explicit evaluation only)
  Mat3 lubrication_and_stresslet, repulsion;
};

std::string number(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

// The data file: a triclinic box with froth's tilt, velocities U' + gdot y e_x (y from ylo = 0) and
// omega = W' - gdot L_y / 2 e_z (LAMMPS's spin offset).
void write_data(const fs::path& path, const LeesEdwardsBox& box, const Evaluation& e) {
  const Vec3& L = box.lengths();
  std::ofstream out(path);
  out << "froth tests/lammps\n\n" << e.positions.size() << " atoms\n1 atom types\n\n";
  out << "0 " << number(L.x()) << " xlo xhi\n0 " << number(L.y()) << " ylo yhi\n0 " << number(L.z())
      << " zlo zhi\n" << number(box.tilt()) << " 0 0 xy xz yz\n\nAtoms # sphere\n\n";
  for (std::size_t i = 0; i < e.positions.size(); ++i)
    out << i + 1 << " 1 " << number(2 * radius) << " 1 " << number(e.positions[i].x()) << " "
        << number(e.positions[i].y()) << " " << number(e.positions[i].z()) << "\n";
  out << "\nVelocities\n\n";
  for (std::size_t i = 0; i < e.positions.size(); ++i) {
    const Vec3 v = e.velocities[i] + Vec3(shear_rate * e.positions[i].y(), 0, 0);
    const Vec3 w = e.spins[i] - Vec3(0, 0, 0.5 * shear_rate * L.y());
    out << i + 1 << " " << number(v.x()) << " " << number(v.y()) << " " << number(v.z()) << " " << number(w.x())
        << " " << number(w.y()) << " " << number(w.z()) << "\n";
  }
}

std::string lammps_input() {
  const double d = 2 * radius;
  std::ostringstream in;
  in << "units lj\natom_style sphere\ndimension 3\nboundary p p p\n"
     << "newton off\ncomm_modify vel yes\nread_data data.lmp\n"
     << "neighbor " << number(0.3 * radius) << " bin\n"
     << "pair_style hybrid/overlay yukawa/colloid " << number(kappa) << " " << number(d + range) << " lubricate "
     << number(viscosity) << " 1 1 " << number(d + h_min) << " " << number(d + h_cut) << " 1 1\n"
     << "pair_coeff * * yukawa/colloid " << number(strength) << " " << number(d + range) << "\n"
     << "pair_coeff * * lubricate\n"
     << "fix shear all deform 1 xy erate " << number(shear_rate) << " remap v flip yes\n"
     << "compute p all pressure NULL virial\n"
     << "compute plub all pressure NULL pair/hybrid lubricate\n"
     << "compute prep all pressure NULL pair/hybrid yukawa/colloid\n"
     << "thermo_style custom step c_p[1] c_p[2] c_p[3] c_p[4] c_p[5] c_p[6] c_plub[1] c_plub[2] c_plub[3] "
        "c_plub[4] c_plub[5] c_plub[6] c_prep[1] c_prep[2] c_prep[3] c_prep[4] c_prep[5] c_prep[6]\n"
     << "thermo_modify format float %.17g\nthermo 1\n"
     << "dump forces all custom 1 forces.txt id fx fy fz tqx tqy tqz\n"
     << "dump_modify forces sort id format float %.17g\n"
     << "timestep 0.05\nrun 1\n";
  return in.str();
}

struct LammpsResult {
  Positions forces, torques;
  Mat3 total = Mat3::Zero(), lubrication = Mat3::Zero(), repulsion = Mat3::Zero();  // -P: as froth's Sigma
  std::string log;
};

// LAMMPS's 6 pressure components (xx yy zz xy xz yz) as froth's Sigma (r_x f_y in xy).
Mat3 stress_of(const std::vector<double>& p) {
  Mat3 s = Mat3::Zero();
  s(0, 0) = -p[0];
  s(1, 1) = -p[1];
  s(2, 2) = -p[2];
  s(0, 1) = -p[3];
  s(0, 2) = -p[4];
  s(1, 2) = -p[5];
  return s;
}

LammpsResult run_lammps(const std::string& label, const LeesEdwardsBox& box, const Evaluation& e) {
  LammpsResult result;
  const std::string binary = lammps_binary();
  if (binary.empty() || binary.find("NOTFOUND") != std::string::npos || !fs::exists(binary)) {
    ADD_FAILURE() << "stock LAMMPS (lmp) was not found when froth was configured: install it with "
                     "scripts/setup.sh (Debian package `lammps`) and re-run cmake";
    return result;
  }
  const fs::path dir = fs::temp_directory_path() / ("froth-lammps-" + std::to_string(::getpid()) + "-" + label);
  fs::create_directories(dir);
  write_data(dir / "data.lmp", box, e);
  std::ofstream(dir / "in.lmp") << lammps_input();
  const auto run = froth::testing::run_command("cd '" + dir.string() + "' && OMP_NUM_THREADS=1 '" + binary +
                                               "' -in in.lmp -log log.lammps -screen none");
  std::ifstream log_file(dir / "log.lammps");
  std::stringstream log;
  log << log_file.rdbuf();
  result.log = log.str();
  if (run.code != 0 || result.log.find("ERROR") != std::string::npos) {
    ADD_FAILURE() << "LAMMPS failed (" << run.code << "):\n" << run.text << "\n" << result.log;
    return result;
  }
  // thermo: the line after the header whose first field is 0
  std::istringstream lines(result.log);
  std::string line;
  bool header = false;
  while (std::getline(lines, line)) {
    if (line.rfind("   Step", 0) == 0 || line.rfind("Step", 0) == 0) {
      header = true;
      continue;
    }
    if (!header) continue;
    std::istringstream fields(line);
    long step = -1;
    std::vector<double> p(18);
    fields >> step;
    for (double& v : p) fields >> v;
    if (!fields || step != 0) continue;
    result.total = stress_of({p.begin(), p.begin() + 6});
    result.lubrication = stress_of({p.begin() + 6, p.begin() + 12});
    result.repulsion = stress_of({p.begin() + 12, p.end()});
    break;
  }
  std::ifstream dump(dir / "forces.txt");
  std::string word;
  while (std::getline(dump, line)) {
    if (line.rfind("ITEM: ATOMS", 0) != 0) continue;
    for (std::size_t i = 0; i < e.positions.size(); ++i) {
      int id;
      Vec3 f, t;
      dump >> id >> f.x() >> f.y() >> f.z() >> t.x() >> t.y() >> t.z();
      result.forces.push_back(f);
      result.torques.push_back(t);
    }
    break;  // step 0 only
  }
  EXPECT_EQ(result.forces.size(), e.positions.size()) << "LAMMPS dump unreadable in " << dir;
  fs::remove_all(dir);
  return result;
}

// max |a - b| / max |b| over every component.
template <class A, class B>
double normwise(const A& actual, const B& expected) {
  double difference = 0, scale = 0;
  for (std::size_t i = 0; i < actual.size(); ++i) {
    difference = std::max(difference, (actual[i] - expected[i]).cwiseAbs().maxCoeff());
    scale = std::max(scale, expected[i].cwiseAbs().maxCoeff());
  }
  return difference / scale;
}

// LAMMPS reports the six components xx yy zz xy xz yz of its (unsymmetrised) virial: froth's
// r_x f_y is its xy. The lower triangle is compared through nothing.
double normwise(const Mat3& actual, const Mat3& expected) {
  const Mat3 upper = actual.triangularView<Eigen::Upper>();
  return (upper - expected).cwiseAbs().maxCoeff() / expected.cwiseAbs().maxCoeff();
}

// Imposed X' of order gdot a (velocities) and gdot (spins).
Evaluation explicit_evaluation(const Setup& s, const LeesEdwardsBox& box) {
  Case c = lammps_model_case(s, "inertial");
  c.run.dt = 0;  // one force evaluation at the imposed velocities: no kick, no drift
  Dynamics d(c, box, s.positions);
  DynamicsState state = d.state();
  std::mt19937_64 g(7);
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    state.velocities[i] = shear_rate * radius * Vec3(uniform(g) - 0.5, uniform(g) - 0.5, uniform(g) - 0.5);
    state.spins[i] = shear_rate * Vec3(uniform(g) - 0.5, uniform(g) - 0.5, uniform(g) - 0.5);
  }
  state.integrator_memory = Eigen::VectorXd::Zero(6 * s.positions.size());
  d.restore(state);
  d.step();
  Evaluation e{d.positions(), state.velocities, state.spins, {}, {}, Mat3::Zero(), Mat3::Zero()};
  const double mass = c.run.density * sphere_volume(radius);
  const double moment = 0.4 * mass * radius * radius;
  const Eigen::VectorXd& a = d.state().integrator_memory;
  for (std::size_t i = 0; i < s.positions.size(); ++i) {
    // stored: F / m - gdot U'_y e_x and T / I
    e.forces.push_back(mass * (a.segment<3>(6 * i) + Vec3(shear_rate * state.velocities[i].y(), 0, 0)));
    e.torques.push_back(moment * a.segment<3>(6 * i + 3));
  }
  e.lubrication_and_stresslet = d.stress().lubrication + d.stress().stresslet;
  e.repulsion = d.stress().direct.at("repulsion");
  return e;
}

Evaluation solved_step(const Setup& s, const LeesEdwardsBox& box) {
  const Case c = lammps_model_case(s, "euler");
  Dynamics d(c, box, s.positions);
  const Positions wrapped = d.positions();
  EXPECT_TRUE(d.step().converged);
  Evaluation e{wrapped, d.velocities(), d.spins(), {}, {}, Mat3::Zero(), Mat3::Zero()};
  e.lubrication_and_stresslet = d.stress().lubrication + d.stress().stresslet;
  e.repulsion = d.stress().direct.at("repulsion");
  return e;
}

struct Fixture {
  LeesEdwardsBox box;
  Setup setup;
};

Fixture fixture() {
  const double edge = std::cbrt(198 * sphere_volume(radius) / 0.3);
  const Vec3 lengths(edge * 1.1, edge, edge / 1.1);
  LeesEdwardsBox box = sheared_box(lengths);
  return {box, configuration(box)};
}

}  // namespace

TEST(Lammps, ForcesTorquesAndVirialAtImposedVelocitiesMatchPairLubricate) {
  const Fixture f = fixture();
  ASSERT_NE(f.box.tilt(), 0.0);
  const Evaluation froth = explicit_evaluation(f.setup, f.box);
  const LammpsResult lammps = run_lammps("explicit", f.box, froth);
  ASSERT_EQ(lammps.forces.size(), froth.forces.size());
  EXPECT_LE(normwise(froth.forces, lammps.forces), tolerance);
  EXPECT_LE(normwise(froth.torques, lammps.torques), tolerance);
  EXPECT_LE(normwise(froth.lubrication_and_stresslet, lammps.lubrication), tolerance)
      << "froth\n" << froth.lubrication_and_stresslet << "\nLAMMPS\n" << lammps.lubrication;
  EXPECT_LE(normwise(froth.repulsion, lammps.repulsion), tolerance)
      << "froth\n" << froth.repulsion << "\nLAMMPS\n" << lammps.repulsion;
  EXPECT_LE(normwise(Mat3(froth.lubrication_and_stresslet + froth.repulsion), lammps.total), tolerance);
  // The configuration exercises what it claims: lubricated pairs across the shifted Lees-Edwards
  // boundary, pairs below the gap floor, an overlapping pair.
  int across = 0, floored = 0, overlapping = 0;
  const Vec3& L = f.box.lengths();
  for (std::size_t i = 0; i < froth.positions.size(); ++i)
    for (std::size_t j = i + 1; j < froth.positions.size(); ++j) {
      const Vec3 raw = froth.positions[j] - froth.positions[i];
      const double gap = f.box.minimum_image(raw).norm() - 2 * radius;
      if (gap > h_cut) continue;
      if (std::abs(raw.y()) > 0.5 * L.y()) ++across;
      if (gap < h_min) ++floored;
      if (gap < 0) ++overlapping;
    }
  EXPECT_GE(across, 4);
  EXPECT_GE(floored, 2);
  EXPECT_GE(overlapping, 1);
  EXPECT_NE(lammps.repulsion(0, 1), 0.0);
}

TEST(Lammps, InertialessSolveBalancesLammpsForcesAndItsStressMatches) {
  const Fixture f = fixture();
  const Evaluation froth = solved_step(f.setup, f.box);
  const LammpsResult lammps = run_lammps("solved", f.box, froth);
  ASSERT_EQ(lammps.forces.size(), froth.positions.size());
  // Force balance: every particle's total LAMMPS force and torque, against the largest repulsion-scale
  // force, vanish to the solver tolerance (times the conditioning).
  // The scale: the repulsion at the overlapping cluster pair (gap -0.02 a).
  const double scale = strength * std::exp(kappa * 0.02 * radius);
  double largest = 0;
  for (std::size_t i = 0; i < lammps.forces.size(); ++i)
    largest = std::max({largest, lammps.forces[i].cwiseAbs().maxCoeff(), lammps.torques[i].cwiseAbs().maxCoeff()});
  EXPECT_LE(largest / scale, tolerance);
  EXPECT_LE(normwise(froth.lubrication_and_stresslet, lammps.lubrication), tolerance)
      << "froth\n" << froth.lubrication_and_stresslet << "\nLAMMPS\n" << lammps.lubrication;
  EXPECT_LE(normwise(froth.repulsion, lammps.repulsion), tolerance);
}
