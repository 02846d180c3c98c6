#!/usr/bin/env bash
# models/dynamic in the hard cells at lower commands than its top one (0.25 m/s, ../hard/): 0.2 and
# 0.15 m/s, the same 20 seeds x 20 s per cell. From the checkout's root.
set -euo pipefail
D=docs/results/dynamic/hard_by_command
for v in 0.2 0.15 0.1; do biped-slope hard --policies models/dynamic --command-speed "$v" --out "$D/v$v"; done
