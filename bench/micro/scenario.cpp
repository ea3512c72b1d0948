#include "bench/micro/scenario.hpp"

#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <tuple>

#include "engine/config/configuration.hpp"
#include "engine/interactions/direct_force.hpp"

namespace froth::micro {

std::string ScenarioKey::label() const {
  std::ostringstream out;
  out << (kind == ParticleKind::sphere ? "sphere" : "bubble") << "/N" << count << "/phi" << phi;
  return out.str();
}

namespace {

std::filesystem::path cache_directory() {
  const char* env = std::getenv("FROTH_MICRO_CACHE");
  return env && *env ? std::filesystem::path(env) : std::filesystem::path("micro-configurations");
}

// The engine's builder, cached on disk: FIRE at N = 8000, phi = 0.5 takes far longer than any kernel.
InitialConfiguration configuration(double radius, int count, double phi) {
  ConfigurationRequest request;
  request.radius = radius;
  request.phi = phi;
  request.count = count;
  request.seed = 1;
  const auto dir = cache_directory();
  const auto path = dir / (configuration_cache_key(request) + ".h5");
  if (std::filesystem::exists(path)) return read_initial_configuration(path.string());
  InitialConfiguration built = build_configuration(request);
  std::filesystem::create_directories(dir);
  write_initial_configuration(path.string(), built);
  return built;
}

Case shear_case(ParticleKind kind, int count, double phi) {
  const Json user = {{"scene", "shear"},
                     {"particles",
                      {{"kind", kind == ParticleKind::sphere ? "sphere" : "bubble"}, {"phi", phi}, {"count", count}}}};
  return load_case(user);
}

// Mirrors the dynamics' choice (engine/dynamics/dynamics.cpp, interaction_range).
double neighbour_range(const Case& c) {
  const double a = c.particles.radius;
  double range = 2 * a + c.model.h_cut;
  for (const auto& law : make_direct_forces(c)) range = std::max(range, law->cutoff());
  return std::max(range, 2 * a);
}

template <int Dof>
void build(Scenario<Dof>& s, ParticleKind kind, int count, double phi) {
  s.case_ = shear_case(kind, count, phi);
  const double a = s.case_.particles.radius;
  const InitialConfiguration config = configuration(a, count, phi);
  s.box = LeesEdwardsBox(config.box_lengths, s.case_.flow.shear_rate);
  s.positions = config.positions;
  s.neighbour_range = neighbour_range(s.case_);
  s.neighbour_skin = 0.3 * a;
  NeighbourList list(s.neighbour_range, s.neighbour_skin);
  list.rebuild(s.positions, s.box);
  s.neighbour_pairs = list.pairs();
  for (const PairIndex& p : s.neighbour_pairs) {
    const Vec3 r = s.box.minimum_image(s.positions[p.j] - s.positions[p.i]);
    if (r.norm() - 2 * a <= s.case_.model.h_cut) s.lubricated.push_back({p.i, p.j, r});
  }
  s.strain_rate(0, 1) = s.strain_rate(1, 0) = 0.5 * s.case_.flow.shear_rate;
  s.lubrication = make_lubrication_model(s.case_);
  s.far_field = far_field_coefficients(s.case_.model.far_field, a, s.case_.flow.viscosity,
                                       count * sphere_volume(a) / s.box.volume());
  evaluate_pairs(s, s.resistances);
  fill_matrix(s, s.resistances, s.matrix);
  s.rhs = Eigen::VectorXd::Zero(Dof * count);
  for (std::size_t k = 0; k < s.lubricated.size(); ++k) {
    s.rhs.template segment<Dof>(Dof * s.lubricated[k].i) += s.resistances[k].drive.template head<Dof>();
    s.rhs.template segment<Dof>(Dof * s.lubricated[k].j) += s.resistances[k].drive.template tail<Dof>();
  }
}

template <int Dof>
const Scenario<Dof>& cached(ParticleKind kind, int count, double phi) {
  static std::map<std::tuple<int, double>, std::unique_ptr<Scenario<Dof>>> built;
  auto& slot = built[{count, phi}];
  if (!slot) {
    slot = std::make_unique<Scenario<Dof>>();
    build(*slot, kind, count, phi);
  }
  return *slot;
}

}  // namespace

const Scenario<3>& bubble_scenario(int count, double phi) { return cached<3>(ParticleKind::bubble, count, phi); }
const Scenario<6>& sphere_scenario(int count, double phi) { return cached<6>(ParticleKind::sphere, count, phi); }

// One pass over the lubricated pairs with the engine's coefficients, `build` turning them into the
// form a kernel measures (the full 12x12 pair_resistance or the assembly's pair_resistance_blocks).
template <int Dof, class Result, class Build>
void evaluate_each_pair(const Scenario<Dof>& s, std::vector<Result>& out, Build build) {
  out.resize(s.lubricated.size());
  const double a = s.case_.particles.radius;
  const double h_min = s.case_.model.h_min;
  const std::string& floor = s.case_.model.gap_floor;
  const int count = static_cast<int>(s.lubricated.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < count; ++k) {
    const Vec3& r = s.lubricated[k].r;
    const double distance = r.norm();
    const LubricationCoefficients c = s.lubrication->coefficients(distance, floored_gap(distance, a, h_min, floor));
    out[k] = build(c, r / distance, s.strain_rate);
  }
}

template <int Dof>
void evaluate_pairs(const Scenario<Dof>& s, std::vector<PairResistance<Dof>>& out) {
  evaluate_each_pair(s, out, pair_resistance<Dof>);
}

template <int Dof>
void evaluate_pair_blocks(const Scenario<Dof>& s, std::vector<PairResistanceBlocks<Dof>>& out) {
  evaluate_each_pair(s, out, pair_resistance_blocks<Dof>);
}

template <int Dof>
void fill_matrix(const Scenario<Dof>& s, const std::vector<PairResistance<Dof>>& resistances,
                 BlockSparseMatrix<Dof>& matrix) {
  const int n = static_cast<int>(s.positions.size());
  matrix.set_pattern(n, s.lubricated);
  const int count = static_cast<int>(s.lubricated.size());
#pragma omp parallel for schedule(static)
  for (int k = 0; k < count; ++k) {
    matrix.set_pair_block(k, resistances[k].matrix.template topRightCorner<Dof, Dof>());
  }
  // Serial: two pairs may share a particle.
  for (int k = 0; k < count; ++k) {
    matrix.diagonal(s.lubricated[k].i) += resistances[k].matrix.template topLeftCorner<Dof, Dof>();
    matrix.diagonal(s.lubricated[k].j) += resistances[k].matrix.template bottomRightCorner<Dof, Dof>();
  }
  for (int i = 0; i < n; ++i) {
    auto& block = matrix.diagonal(i);
    block.template topLeftCorner<3, 3>() += s.far_field.drag * Mat3::Identity();
    if constexpr (Dof == 6) block.template bottomRightCorner<3, 3>() += s.far_field.spin * Mat3::Identity();
  }
}

template void evaluate_pairs<3>(const Scenario<3>&, std::vector<PairResistance<3>>&);
template void evaluate_pairs<6>(const Scenario<6>&, std::vector<PairResistance<6>>&);
template void evaluate_pair_blocks<3>(const Scenario<3>&, std::vector<PairResistanceBlocks<3>>&);
template void evaluate_pair_blocks<6>(const Scenario<6>&, std::vector<PairResistanceBlocks<6>>&);
template void fill_matrix<3>(const Scenario<3>&, const std::vector<PairResistance<3>>&, BlockSparseMatrix<3>&);
template void fill_matrix<6>(const Scenario<6>&, const std::vector<PairResistance<6>>&, BlockSparseMatrix<6>&);

}  // namespace froth::micro
