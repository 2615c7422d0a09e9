#!/usr/bin/env bash
# The five flights of the session 3 estimator study (docs/RESULTS.md): arena figure8 60 s seeds
# 1 and 2, arena yaw_sweep 30 s seed 3, arena aggressive 30 s seed 4, warehouse figure8 30 s seed 5.
# Usage: scripts/study/flights.sh [BUILD_DIR] [OUT_DIR]
set -euo pipefail
frlio="${1:-build}/apps/frlio"
out="${2:-results/study/flights}"
mkdir -p "$out"
sim() { [ -d "$out/$1" ] || "$frlio" sim --quiet --out "$out/$1" "${@:2}" > /dev/null; }
sim a_f8_s1 --scene arena --trajectory figure8 --duration 60 --seed 1
sim a_f8_s2 --scene arena --trajectory figure8 --duration 60 --seed 2
sim a_yaw_s3 --scene arena --trajectory yaw_sweep --duration 30 --seed 3
sim a_agg_s4 --scene arena --trajectory aggressive --duration 30 --seed 4
sim w_f8_s5 --scene warehouse --trajectory figure8 --duration 30 --seed 5
