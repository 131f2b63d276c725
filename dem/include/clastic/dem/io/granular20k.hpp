// The granular20k benchmark scene (examples/bench/README.md): 20,000 spheres in a fully
// periodic box, linear spring-dashpot contacts with Coulomb friction, phase A of affine
// isotropic compression (edge scale 0.80540 over 20,000 steps) and phase B at fixed volume.
#pragma once

#include "clastic/dem/engine/system.hpp"
#include "clastic/dem/io/ball_csv.hpp"

#include <string>

namespace clastic::dem::granular20k {

inline constexpr double kn = 2000.0;         // N/m
inline constexpr double ks = 2.0 / 7.0 * kn; // N/m
inline constexpr double gamma_n = 2.0e4;     // 1/s
inline constexpr double gamma_t = 1.0e4;     // 1/s
inline constexpr double mu = 0.5;
inline constexpr double dt = 1.0e-6; // s
inline constexpr long steps_a = 20000;
inline constexpr long steps_b = 10000;
inline constexpr double edge_scale = 0.80540;
// What the peer code gave (README): contacts and pressure at the end of each phase.
inline constexpr double peer_contacts_a = 50088, peer_pressure_a = 13.4e3;
inline constexpr double peer_contacts_b = 49726, peer_pressure_b = 12.7e3;
inline constexpr double peer_rate_1t = 1.11e7, peer_rate_a_1t = 1.40e7, peer_rate_b_1t = 7.8e6;
inline constexpr double peer_rate_2t = 1.68e7;

/// Set `s` up from the initial state: physics as described, phase A box velocity on.
/// `n_steps_a` sets the duration of phase A (the shrink rate keeps the final scale).
void setup(System& s, const BallFile& initial, double skin, long n_steps_a = steps_a);

/// The exact initial state, relative to the source tree: a ball record (ball_csv.hpp).
inline constexpr const char* initial_file = "examples/bench/granular20k_initial.h5";

} // namespace clastic::dem::granular20k
