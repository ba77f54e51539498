#!/usr/bin/env bash
# Where a phase-2 iteration's CPU time goes: perf (cpu-clock, DWARF call graphs) over
# `ftcpg bench train --config configs/fault_HR.toml`, then each part's inclusive share of all
# samples (both cores) as JSON.
#
#   docs/benchmarks/profile.sh FTCPG_BINARY [ITERATIONS]
set -euo pipefail
bin=$1 iterations=${2:-3}
data=$(mktemp)
perf record -q -e cpu-clock -F 400 --call-graph dwarf,16384 -o "$data" \
  "$bin" bench train --config configs/fault_HR.toml --iterations "$iterations" > /dev/null 2>&1
perf report -i "$data" --children --sort symbol --stdio -g none 2>/dev/null |
  python3 -c '
import json, re, sys
parts = {
  "physics step (Simulation::step)": "ftcpg_sim::simulation::Simulation::step",
  "  rapier step": "rapier3d::pipeline::physics_world::PhysicsWorld::step",
  "    multibody mass matrix + Coriolis (update_mass_matrix)": "Multibody::update_mass_matrix",
  "    LU factorisations (LU::new)": "nalgebra::linalg::lu::LU<T,R,C>::new",
  "    LU solves (LU::solve_mut)": "nalgebra::linalg::lu::LU<T,D,D>::solve_mut",
  "    generalized accelerations (update_acceleration)": "Multibody::update_acceleration",
  "    forward kinematics + body Jacobians": "Multibody::forward_kinematics",
  "    contact constraints (generate, M^-1 J per row)": "GenericContactConstraintBuilder::generate",
  "    joint-limit constraints": "MultibodyJoint::velocity_constraints",
  "    velocity solver iterations (solve_pass)": "staged_island_solver::solve::solve_pass",
  "    collision detection (narrow phase)": "NarrowPhase>::compute_contacts",
  "episode resets (Simulation::reset, terrain)": "ftcpg_sim::simulation::Simulation::reset",
  "frozen pi^h forward (ftcpg-nn)": "ftcpg_nn::runtime::Network::run",
  "MLP forward (rollout pi^f + learning)": "ftcpg_train::nn::mlp::Mlp::forward",
  "MLP backward (learning)": "ftcpg_train::nn::mlp::Mlp::backward",
  "PPO policy loss (actor fwd+bwd)": "ActorCritic::policy_loss",
  "PPO value loss (critic fwd+bwd)": "ActorCritic::value_loss",
  "matrix products (gemm crate)": "gemm_f32::gemm::f32::fma::gemm_basic",
  "ELU (libm::expm1f)": "libm::math::expm1f::expm1f",
  "malloc": "_int_malloc",
}
rows = {}
for line in sys.stdin:
    m = re.match(r"\s+([0-9.]+)%\s+([0-9.]+)%\s+\[\.\]\s+(.*)", line)
    if not m: continue
    children, sym = float(m.group(1)), m.group(3)
    for name, pat in parts.items():
        if pat in sym and "inlined" not in sym and name not in rows:
            rows[name] = children
print(json.dumps({name: rows.get(name) for name in parts}, indent=1))
'
rm -f "$data"
