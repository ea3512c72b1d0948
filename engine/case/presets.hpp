#pragma once
// The default tables behind resolve_case (physics.md 1, 9, 13), readable by the scene and
// interaction code so that no default is written twice. Every length is a multiple of the radius a.
// Precedence (lowest first): preset_defaults(preset, kind) < scene_defaults(scene, kind) < the case.
#include <array>
#include <string>
#include <string_view>

#include "engine/case/case.hpp"

namespace froth {

// A computed default rounded to 15 significant digits where that moves it by at most 2 ulp, so that
// 1.8 a at a = 0.4 is the 0.72 a user would write (the product in binary is 0.7200000000000001) and
// both spell one case; values that are not short decimals (50 / 0.35) keep every digit.
double tidy_default(double value);

// Built-in defaults of one (preset, kind) in the shape of a resolved case: sections `seed`, `model`,
// `flow`, `run`, `solver`, `output`. Direct forces that are off are null. Lengths scale with `radius`.
Json preset_defaults(std::string_view preset, ParticleKind kind, double radius);

// The parameter objects a direct force takes when a case switches it on (its object merges into
// these, also where the preset leaves the force off): one key per registered law (lj, elastic,
// repulsion; each law's schema().switched_on, engine/interactions/<law>.hpp; lj without its cutoff,
// 2.5 sigma of the resolved sigma).
Json direct_force_templates(std::string_view preset, ParticleKind kind, double radius);

// A scene's overlay on the preset defaults: the sections it changes plus `scene_params` with every
// scene parameter's default (null = not set, e.g. no duration).
Json scene_defaults(std::string_view scene, ParticleKind kind, double radius);

// Scenes whose run length is a strain (accept run.strain, run.steady_from, run.block_strain).
bool scene_runs_by_strain(std::string_view scene);

// Largest xi = h/a at which every active lubrication coefficient is still positive (physics.md 4):
// spheres 1 (L = ln(1/xi) turns negative); bubble `exact` exp(c0) with
// c0 = 2 (gamma_E + ln 2) - R0 / (2 pi mu a) of the far field; bubble `published` exp(2 (gamma_E + ln 2)).
// `model` is the lubrication (spheres) or bubble_squeeze (bubbles) name.
double lubrication_xi_limit(ParticleKind kind, std::string_view model, std::string_view far_field);

// The same for the squeeze coefficient a_sq alone: what limits scene squeeze, where two bodies
// approach head on and slide, pump and twist never act. Spheres: the root of a_sq (`full` and
// `published` 1.71, `lammps` larger); bubbles as lubrication_xi_limit.
double squeeze_xi_limit(ParticleKind kind, std::string_view model, std::string_view far_field);

// Scene push (physics.md 13): periodic box 8 x 4 x 4 and the four bodies, in units of d = 2a.
// Body 0 is pushed along +x, body 1 is the second bubble, bodies 2 and 3 form the gate.
inline constexpr std::array<double, 3> push_box_in_diameters = {8.0, 4.0, 4.0};
inline constexpr std::array<std::array<double, 3>, 4> push_positions_in_diameters = {{
    {-1.05, 0.0, 0.0}, {0.0, 0.0, 0.0}, {1.1, 0.55, 0.0}, {1.1, -0.55, 0.0}}};

// Scene squeeze: its two bodies.
inline constexpr int squeeze_body_count = 2;

}  // namespace froth
