#!/usr/bin/env bash
# Regenerates the committed SUMO sources of the shipped scenarios with the learn2drive binary
# (the same code every run uses). tests: SumoScenarios.CommittedSourcesAreReproducible checks that
# these files are what the current code writes.
#   sumo_scenarios/generate.sh [path/to/learn2drive [output root, default: this folder]]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
bin="${1:-$here/../build/tools/learn2drive}"
out="${2:-$here}"
"$bin" run --scenario ring --ring-length 260 --vehicles 22 --write-sumo-sources "$out/ring_260"
"$bin" run --scenario ring --ring-length 230 --vehicles 22 --write-sumo-sources "$out/ring_230"
"$bin" run --scenario platoon --vehicles 5 --av 2 --write-sumo-sources "$out/platoon_5"
"$bin" run --scenario platoon --vehicles 10 --av 2,6 --write-sumo-sources "$out/platoon_10"
"$bin" run --scenario freeway --write-sumo-sources "$out/freeway"
"$bin" run --scenario ring2 --write-sumo-sources "$out/ring2"
