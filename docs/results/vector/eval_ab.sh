#!/usr/bin/env bash
# The evaluation engine's wall time on the quick benchmark's grid (7 slopes x 7 seeds x 20 s, 2 workers)
# for cop and models/residual: an old tree (the issue's "today", c54589b) against this one, in turn, twice.
# From the checkout's root, with the old tree checked out beside it:
#   git worktree add /tmp/issue29 c54589b
#   bash docs/results/vector/eval_ab.sh /tmp/issue29        # writes docs/results/vector/eval_ab.md
# Each `python -m biped_slope_env.cli` imports the tree it runs in (its working directory comes first).
set -euo pipefail
OLD=$(cd "$1" && pwd); NEW=$(pwd); OUT=$NEW/docs/results/vector/eval_ab.md
PY=${PYTHON:-python}
TMP=$(mktemp -d)
{
  echo "Made by \`bash docs/results/vector/eval_ab.sh $1\` (old: $(git -C "$OLD" rev-parse --short HEAD), new: $(git rev-parse --short HEAD)); $(date -u +%F)."
  echo
  echo "| round | tree | policy | wall s |"
  echo "|---|---|---|---|"
} > "$OUT.tmp"
for rep in 1 2; do
  for tree in "$OLD" "$NEW"; do
    for pol in cop models/residual; do
      t0=$(date +%s.%N)
      (cd "$tree" && $PY -m biped_slope_env.cli evaluate --policy $pol --slopes -15 -10 -5 0 5 10 15 \
        --episodes 7 --seconds 20 --workers 2 --json "$TMP/e.json" > /dev/null 2>&1)
      t1=$(date +%s.%N)
      name=$([ "$tree" = "$OLD" ] && echo old || echo new)
      printf "| %s | %s | %s | %.1f |\n" $rep $name $pol "$(echo "$t1 - $t0" | bc)" | tee -a "$OUT.tmp"
    done
  done
done
mv "$OUT.tmp" "$OUT"
rm -rf "$TMP"
