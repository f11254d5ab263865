#!/usr/bin/env bash
# Mutation testing of the physics (docs/verification.md, "Mutation testing"): the
# derivative (Model::evaluate and the term files of src/flight/terms/, the mass-matrix solve, the
# interpolated vehicle, gravity), the P-delta stiffness, the loads (force summation), the control law (the shaping filter
# and actuator, actuator_derivatives) and the slosh analog, against the fast oracle tests
# (the verification group, tests/verification/) and the library's unit tests; the linearization and the trust
# checks' growth detector (src/linear/linearize.rs, src/analysis/trust.rs, src/numerics/signal.rs) likewise. cargo-mutants is a dev tool, installed here, not a dependency; CI
# does not run this.
#
# For a two-core machine: the mutants are built with the release profile (the dependencies
# as already built in target/; lvwind itself at opt-level 1 with incremental compilation,
# so one mutant builds in about 20 s), one at a time (in place, so never in parallel), in a copy of the tree that keeps its
# target/ between runs. All 1,293 mutants of those functions take about 11 hours; by default
# one in SHARDS (default 13; round-robin over the list, so every function is sampled) is tried.
#
# Usage: scripts/mutants.sh [SCRATCH_DIR] [extra cargo-mutants args...]
#   SHARDS=13 (default; SHARDS=1 tries them all). Results: SCRATCH_DIR/mutants.out/.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
scratch="${1:-/tmp/lvwind-mutants}"
shift || true
shards="${SHARDS:-13}"

if ! cargo mutants --version >/dev/null 2>&1; then
  cargo install --locked cargo-mutants
fi

# a copy of the tree with its target/ (the first copy is the slow part; later runs reuse it)
if [[ ! -d "$scratch/tree/target" ]]; then
  mkdir -p "$scratch/tree"
  cp -a "$here/target" "$scratch/tree/"
fi
# fresh modification times (cp -r, not -a): an interrupted in-place run may have left a
# mutant built from a newer file than the one copied back
for f in Cargo.toml Cargo.lock src tests benches assets profiles docs; do
  rm -rf "${scratch:?}/tree/$f"
  cp -r "$here/$f" "$scratch/tree/"
done

cd "$scratch/tree"
export CARGO_INCREMENTAL=1
exec cargo mutants \
  --in-place \
  --profile release \
  --cargo-arg=--config=profile.release.package.lvwind.opt-level=1 \
  --cargo-arg=--test=verification --cargo-arg=--lib \
  --baseline run \
  --timeout 45 \
  --output "$scratch" \
  --file src/flight/model.rs --file src/flight/terms/air.rs --file src/flight/terms/autopilot.rs --file src/flight/terms/thrust.rs --file src/flight/terms/aerodynamics.rs --file src/flight/terms/pdelta.rs --file src/flight/terms/mass_matrix.rs --file src/flight/terms/rigid_body.rs --file src/flight/terms/bending.rs --file src/flight/terms/slosh.rs --file src/flight/terms/kinematics.rs --file src/flight/loads.rs --file src/flight/state.rs \
  --file src/control/law.rs --file src/vehicle/slosh.rs --file src/vehicle/at.rs --file src/environment/gravity.rs \
  --file src/linear/linearize.rs --file src/analysis/trust.rs --file src/numerics/signal.rs --file src/vehicle/snapshot.rs \
  --re 'in (Model<.a>::evaluate|Model<.a>::evaluate_inline|Model<.a>::forces|right_hand_side|air_data|autopilot|thrust_and_gimbal|aero_loads|local_angle_of_attack|geometric_stiffness|drag_moment|inertia_sums|mass_matrix_parts|solve_structured|cholesky_solve|dot_in_blocks|state_derivative|ElasticState::new|force_summation|sweep|largest_of|segment_loads_n|concentrated_loads|edge_deflections|actuator_derivatives|cylinder_analog|SloshAnalog::frequency_rad_s|Gravity::at|Vehicle::at|IntervalTerms::compute|IntervalTerms::segment|SegmentColumns::compute|linearize|growth|window_amplitudes|oscillatory_part)$' \
  --shard "1/$shards" --sharding round-robin \
  "$@"
