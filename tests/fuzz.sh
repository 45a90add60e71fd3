#!/usr/bin/env bash
# The fuzz run (not part of CI's default run): every target for a fixed budget of mutated inputs,
# seeded, in release mode. Failures are written to tests/fuzz-corpus/TARGET/ (commit them: the
# corpus test replays them in CI). Usage: bash tests/fuzz.sh [INPUTS_PER_TARGET] [SEED] [TARGET...]
#
# Coverage guided (libFuzzer through bolero, stable Rust, no sanitizer):
#   bash tests/fuzz.sh --coverage TARGET [SECONDS]
# seeds a scratch corpus with the same seeds and committed corpus, runs the target of
# tests/coverage_fuzz.rs for SECONDS (default 300), and writes crashes to tests/fuzz-corpus/TARGET/.
# Needs `cargo install cargo-bolero` (done here when missing).
set -euo pipefail
cd "$(dirname "$0")/.."
seeds_of() {
  case "$1" in
    import|fit) echo tests/fuzz-seeds/import ;;
    catalogue) echo assets/springs ;;
    patients) echo assets/patients ;;
    project) echo assets ;;
    rig) echo assets/rig-sample-raw.csv assets/rig-sample-paper-states.csv ;;
    cli) echo tests/fuzz-seeds/cli ;;
    *) echo "tests/fuzz.sh: unknown target $1" >&2; exit 2 ;;
  esac
}
if [ "${1:-}" = "--coverage" ]; then
  t="${2:?tests/fuzz.sh --coverage TARGET [SECONDS]}"
  secs="${3:-300}"
  command -v cargo-bolero >/dev/null || cargo install cargo-bolero --locked
  corpus="target/coverage-corpus/$t"
  mkdir -p "$corpus" "tests/fuzz-corpus/$t"
  for s in $(seeds_of "$t") "tests/fuzz-corpus/$t"; do
    if [ -d "$s" ]; then find "$s" -maxdepth 1 -type f -exec cp {} "$corpus/" \; ; else cp "$s" "$corpus/"; fi
  done
  cargo bolero test --sanitizer NONE -p poise-fuzz --corpus-dir "$corpus" \
    --crashes-dir "tests/fuzz-corpus/$t" -T "${secs}s" "$t"
  exit 0
fi
inputs="${1:-1000000}"
seed="${2:-1}"
shift $(( $# > 2 ? 2 : $# ))
targets=("${@:-import project rig cli fit catalogue patients}")
data="${POISE_SHARED_DATA:-}"
for d in ../shared/data shared/data ../../shared/data; do
  [ -z "$data" ] && [ -d "$d/vhb4910" ] && data="$d"
done
cargo build --release -p poise-app --features fuzz --example fuzz
bin=target/release/examples/fuzz
for t in ${targets[*]}; do
  case "$t" in
    import) seeds=(--seeds tests/fuzz-seeds/import --seeds assets/rig-sample-raw.csv --seeds assets/rig-sample-paper-states.csv) ;;
    project) seeds=(--seeds assets) ;;
    rig) seeds=(--seeds assets/rig-sample-raw.csv --seeds assets/rig-sample-paper-states.csv) ;;
    cli) seeds=(--seeds tests/fuzz-seeds/cli) ;;
    fit) seeds=(--seeds tests/fuzz-seeds/import) ;;
    catalogue) seeds=(--seeds assets/springs) ;;
    patients) seeds=(--seeds assets/patients) ;;
    *) echo "tests/fuzz.sh: unknown target $t" >&2; exit 2 ;;
  esac
  # The real tensile exports (their first 16 KiB) seed the importer and the fit where present.
  if [ -n "$data" ] && { [ "$t" = import ] || [ "$t" = fit ]; }; then
    seeds+=(--seeds "$data/vhb4910")
  fi
  n="$inputs"
  # A fit costs milliseconds: a tenth of the budget.
  [ "$t" = fit ] && n=$(( inputs / 10 ))
  "$bin" --target "$t" --inputs "$n" --seed "$seed" "${seeds[@]}" --corpus tests/fuzz-corpus
done
