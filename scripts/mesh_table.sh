#!/usr/bin/env bash
# Generates every shipped space spec and prints a Markdown table of tets, TetGen seconds,
# spacemesh's own overhead (domain, lift, refinement bookkeeping), check seconds, .vtu write
# seconds and .vtu size. Usage: scripts/mesh_table.sh [BUILD_DIR]
set -euo pipefail
build=${1:-build}
spacemesh="$build/apps/spacemesh"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
echo "| space | tets | TetGen s | overhead s | check s | write s | .vtu size |"
echo "|---|---:|---:|---:|---:|---:|---:|"
for spec in data/spaces/*.toml; do
  name=$(basename "$spec" .toml)
  line=$("$spacemesh" generate --spec "$spec" --quiet -o "$work/$name.vtu" 2>/dev/null | tail -1)
  # "<file>: V vertices, T tets; TetGen A s, overhead B s, checks C s; ..."
  tets=$(sed -E 's/.* ([0-9]+) tets;.*/\1/' <<<"$line")
  tetgen=$(sed -E 's/.*TetGen ([0-9.]+) s.*/\1/' <<<"$line")
  overhead=$(sed -E 's/.*overhead ([0-9.]+) s.*/\1/' <<<"$line")
  checks=$(sed -E 's/.*checks ([0-9.]+) s.*/\1/' <<<"$line")
  write=$(sed -E 's/.*write ([0-9.]+) s.*/\1/' <<<"$line")
  size=$(du -h "$work/$name.vtu" | cut -f1)
  echo "| $name | $tets | $tetgen | $overhead | $checks | $write | $size |"
done
