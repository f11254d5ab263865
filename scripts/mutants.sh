#!/usr/bin/env bash
# Mutation testing of the physics (docs/verification.md, "Mutation testing"): the
# derivative (src/dynamics.rs), the P-delta stiffness (src/pdelta.rs), the loads
# (src/loads.rs), the control law (src/control.rs: the filter and actuator) and the slosh
# model (src/vehicle/slosh.rs), against the fast physics tests: tests/oracles.rs and the
# library's unit tests of those modules. cargo-mutants is a dev tool, installed here, not a
# dependency; CI does not run this.
#
# For a two-core machine: the mutants are built with the release profile in a copy of the
# tree that reuses an already built target/ (so only lvwind itself recompiles), one at a
# time. Usage: scripts/mutants.sh [SCRATCH_DIR] [extra cargo-mutants args...]
# (default scratch /tmp/lvwind-mutants); the results land in SCRATCH_DIR/mutants.out.
set -euo pipefail
here="$(cd "$(dirname "$0")/.." && pwd)"
scratch="${1:-/tmp/lvwind-mutants}"
shift || true

if ! cargo mutants --version >/dev/null 2>&1; then
  cargo install --locked cargo-mutants
fi

# a copy of the tree with its target/ (the first copy is the slow part; later runs reuse it)
if [[ ! -d "$scratch/tree/target" ]]; then
  mkdir -p "$scratch/tree"
  cp -a "$here/target" "$scratch/tree/"
fi
for f in Cargo.toml Cargo.lock src tests benches assets profiles docs; do
  rm -rf "${scratch:?}/tree/$f"
  cp -a "$here/$f" "$scratch/tree/"
done

cd "$scratch/tree"
exec cargo mutants \
  --in-place \
  --profile release \
  --jobs 1 \
  --baseline run \
  --timeout 600 \
  --output "$scratch" \
  --file src/dynamics.rs --file src/loads.rs --file src/pdelta.rs \
  --file src/control.rs --file src/vehicle/slosh.rs \
  --re 'Model::evaluate|solve_mass_matrix|fn properties|Gravity::at|bending_moments|geometric_stiffness|actuator_derivatives|cylinder_analog|SloshAnalog::frequency_rad_s' \
  "$@" \
  -- --test oracles --lib -- dynamics:: loads:: pdelta:: control:: slosh:: oracles
