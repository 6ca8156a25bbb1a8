#!/usr/bin/env bash
# Accuracy of ilm-localize on simulated logs of every trajectory, with and without odometry, with
# the paper's detection noise and with a detector that also makes mistakes. Prints a Markdown table
# (the one in docs/accuracy.md). Usage: tools/evaluate_trajectories.sh [SEED] (build first:
# deploy/build.sh)
#
# tools/evaluate_trajectories.sh --amcl [SEED] instead compares ILM + odometry EKF with the aMCL
# baseline (ilm-localize --solver amcl, 200 particles) on the paper's field-test shapes C, X and
# zigzag (paper, "Field Test"), paper and hard detections, with each one's time per frame.
# tools/evaluate_trajectories.sh --fusion [SEED] compares the two PoseFusion filters behind the same
# ILM tracker (ilm-localize --fusion ekf, EkfFusion, and --fusion particle, ParticleFusion with
# 200 particles) on C, X and zigzag, paper and hard detections, with each one's time per frame.
# ILM_BIN=DIR takes the binaries from DIR instead of build/release/tools.
set -euo pipefail
cd "$(dirname "$0")/.."
mode=ilm
if [ "${1:-}" = "--amcl" ]; then mode=amcl; shift; fi
if [ "${1:-}" = "--fusion" ]; then mode=fusion; shift; fi
seed=${1:-3}
bin=${ILM_BIN:-build/release/tools}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hard="--misclassification 0.05 --false-positives 0.3 --miss-rate 0.1"
rmse() { grep "$1" | grep -o "position RMSE [0-9.e+-]*" | cut -d' ' -f3; }
heading() { grep "$1" | grep -o "heading RMSE [0-9.e+-]*" | cut -d' ' -f3; }
per_frame() { grep -o "mean time per frame: [0-9.e+-]*" | cut -d' ' -f5; }
if [ "$mode" = amcl ]; then
  echo "| trajectory | detections | ILM + odometry EKF | EKF heading | ILM time per frame | aMCL (200 particles) | aMCL heading | aMCL time per frame |"
  echo "|---|---|---|---|---|---|---|---|"
  for shape in c x zigzag; do
    for noise in paper hard; do
      extra=""; [ "$noise" = hard ] && extra=$hard
      # shellcheck disable=SC2086
      "$bin/ilm-make-sample-log" --shape "$shape" --seed "$seed" $extra --out "$tmp/log.jsonl"
      ilm=$("$bin/ilm-localize" "$tmp/log.jsonl" 2>&1 >/dev/null)
      amcl=$("$bin/ilm-localize" "$tmp/log.jsonl" --solver amcl 2>&1 >/dev/null)
      printf "| %s | %s | %.3f m | %.2f deg | %.1f us | %.3f m | %.2f deg | %.1f us |\n" "$shape" "$noise" \
        "$(echo "$ilm" | rmse EKF)" "$(echo "$ilm" | heading EKF)" "$(echo "$ilm" | per_frame)" \
        "$(echo "$amcl" | rmse aMCL)" "$(echo "$amcl" | heading aMCL)" "$(echo "$amcl" | per_frame)"
    done
  done
  exit 0
fi
if [ "$mode" = fusion ]; then
  echo "| trajectory | detections | ILM + EKF (EkfFusion) | EKF heading | time per frame | ILM + particle filter (200) | PF heading | time per frame |"
  echo "|---|---|---|---|---|---|---|---|"
  for shape in c x zigzag; do
    for noise in paper hard; do
      extra=""; [ "$noise" = hard ] && extra=$hard
      # shellcheck disable=SC2086
      "$bin/ilm-make-sample-log" --shape "$shape" --seed "$seed" $extra --out "$tmp/log.jsonl"
      ekf=$("$bin/ilm-localize" "$tmp/log.jsonl" --fusion ekf 2>&1 >/dev/null)
      pf=$("$bin/ilm-localize" "$tmp/log.jsonl" --fusion particle 2>&1 >/dev/null)
      printf "| %s | %s | %.3f m | %.2f deg | %.1f us | %.3f m | %.2f deg | %.1f us |\n" "$shape" "$noise" \
        "$(echo "$ekf" | rmse EKF)" "$(echo "$ekf" | heading EKF)" "$(echo "$ekf" | per_frame)" \
        "$(echo "$pf" | rmse "particle filter")" "$(echo "$pf" | heading "particle filter")" "$(echo "$pf" | per_frame)"
    done
  done
  exit 0
fi
echo "| trajectory | detections | frames localized | ILM per frame, no odometry | ILM per frame, with odometry | ILM + odometry EKF | EKF heading |"
echo "|---|---|---|---|---|---|---|"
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
