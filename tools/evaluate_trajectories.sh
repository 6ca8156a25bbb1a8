#!/usr/bin/env bash
# Accuracy of ilm-localize on simulated logs of every trajectory, with and without odometry, with
# the paper's detection noise and with a detector that also makes mistakes. Prints a Markdown table
# (the one in README.md). Usage: tools/evaluate_trajectories.sh [SEED] (build first: deploy/build.sh)
set -euo pipefail
cd "$(dirname "$0")/.."
seed=${1:-3}
bin=build/release/tools
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hard="--misclassification 0.05 --false-positives 0.3 --miss-rate 0.1"
echo "| trajectory | detections | frames localized | ILM per frame, no odometry | ILM per frame, with odometry | ILM + odometry EKF | EKF heading |"
echo "|---|---|---|---|---|---|---|"
rmse() { grep "$1" | grep -o "position RMSE [0-9.e+-]*" | cut -d' ' -f3; }
heading() { grep "$1" | grep -o "heading RMSE [0-9.e+-]*" | cut -d' ' -f3; }
for shape in rectangle c x zigzag random_walk; do
  for noise in paper hard; do
    extra=""; [ "$noise" = hard ] && extra=$hard
    # shellcheck disable=SC2086
    "$bin/ilm-make-sample-log" --shape "$shape" --seed "$seed" $extra --out "$tmp/log.jsonl"
    # shellcheck disable=SC2086
    "$bin/ilm-make-sample-log" --shape "$shape" --seed "$seed" $extra --no-odometry --out "$tmp/frames.jsonl"
    fused=$("$bin/ilm-localize" "$tmp/log.jsonl" 2>&1 >/dev/null)
    alone=$("$bin/ilm-localize" "$tmp/frames.jsonl" 2>&1 >/dev/null)
    localized=$(echo "$fused" | grep -o "localized ([0-9.]*" | cut -d'(' -f2)
    printf "| %s | %s | %.1f %% | %.3f m | %.3f m | %.3f m | %.2f deg |\n" "$shape" "$noise" "$localized" \
      "$(echo "$alone" | rmse "ILM per frame")" "$(echo "$fused" | rmse "ILM per frame")" \
      "$(echo "$fused" | rmse EKF)" "$(echo "$fused" | heading EKF)"
  done
done
