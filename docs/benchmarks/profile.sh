#!/usr/bin/env bash
# Where a phase-2 training iteration's CPU time goes: perf (cpu-clock) over
# `ftcpg bench train --config configs/fault_HR.toml`, each sample charged to the function it
# was in (self time; both cores), summed by part. Prints JSON: per part, the percentage of all
# samples and its largest functions.
#
#   docs/benchmarks/profile.sh FTCPG_BINARY [ITERATIONS] [SKIP_MS]
#
# SKIP_MS (default 0) starts sampling that many milliseconds after launch, so that the set-up
# (256 environments built, the first iteration) is left out as `bench train`'s figures leave it
# out: with it, a 6-iteration profile charged several percent to building terrains and to page
# faults that a training run pays once.
set -euo pipefail
bin=$1 iterations=${2:-6} skip_ms=${3:-0}
data=$(mktemp)
perf record -q -e cpu-clock -F 2000 -D "$skip_ms" -o "$data" \
  "$bin" bench train --config configs/fault_HR.toml --iterations "$iterations" > /dev/null 2>&1
perf report -i "$data" --no-children --sort symbol --stdio 2>/dev/null |
  python3 -c '
import json, re, sys
# The first pattern a function matches names its part.
parts = [
  ("physics: multibody mass matrix and Coriolis terms", r"quadform|update_mass_matrix|_on_columns"),
  ("physics: LU factorisation", r"lu::LU<T,R,C>::new"),
  ("physics: LU solves (M^-1 J per constraint row, accelerations)", r"lu::LU<T,D,D>::solve_mut"),
  ("physics: forward kinematics, Jacobians, velocities, accelerations", r"Multibody::|MultibodyJoint::|multibody_joint"),
  ("physics: collision detection (parry3d, narrow and broad phase)", r"parry3d|narrow_phase|broad_phase|contact_clustering|contact_manifold|HeightField"),
  ("physics: constraint solver (contacts, joints)", r"rapier3d::dynamics::solver|constraint"),
  ("physics: other rapier", r"rapier3d"),
  ("episode resets: terrain heightfield", r"Terrain::|sinf|cosf"),
  ("learning and rollout: ELU (libm::expm1f, ftcpg_nn::elu)", r"expm1f|ftcpg_nn::elu"),
  ("networks: frozen pi^h forward (ftcpg-nn)", r"ftcpg_nn"),
  ("learning and rollout: matrix products (gemm)", r"gemm"),
  ("learning: rest of ftcpg-learn and ftcpg-train", r"ftcpg_learn|ftcpg_train"),
  ("env, CPG, controller (ftcpg-env, -cpg, -sim, -robot, -rand)", r"ftcpg_env|ftcpg_cpg|ftcpg_sim|ftcpg_robot|ftcpg_control|ftcpg_rand"),
  ("allocation and copies (malloc, free, memmove, memset)", r"malloc|free|memmove|memset|memcpy|_int_|realloc"),
  ("rayon and closures", r"rayon|call_mut|FnMut|FnOnce"),
  ("kernel", r"^\[k\]"),
]
totals, tops = {}, {}
for line in sys.stdin:
    m = re.match(r"\s+([0-9.]+)%\s+(\[[.k]\])\s+(.*?)\s*$", line)
    if not m: continue
    share, kind, sym = float(m.group(1)), m.group(2), m.group(3)
    name = next((n for n, p in parts if re.search(p, kind + " " + sym if p.startswith("^") else sym)), "other")
    totals[name] = totals.get(name, 0.0) + share
    tops.setdefault(name, []).append((share, sym[:90]))
order = [n for n, _ in parts] + ["other"]
print(json.dumps({n: {"percent": round(totals[n], 2), "largest": [f"{s:.2f} {f}" for s, f in sorted(tops[n], reverse=True)[:3]]}
                  for n in order if n in totals}, indent=1))
'
rm -f "$data"
