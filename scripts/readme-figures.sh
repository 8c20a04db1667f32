#!/usr/bin/env bash
# Regenerates the figures shown in the README (docs/img/) from the paper study.
set -euo pipefail
cd "$(dirname "$0")/.."
out=$(mktemp -d)
build/quadwind paper --out "$out" >/dev/null
mkdir -p docs/img
cp "$out/figures/hover_attitude.png" docs/img/hover_attitude.png
cp "$out/hover/both/figures/wind.png" docs/img/hover_both_wind.png
rm -rf "$out"
echo "docs/img/ updated"
