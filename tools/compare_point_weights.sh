#!/usr/bin/env bash
# Camera-mode logs (ilm-make-sample-log --camera, docs/camera.md) localized twice with ilm-localize:
# each projected point weighted by its propagated covariance (--point-weights covariance, the
# default) and by its confidence alone (--point-weights unit). Every trajectory, SEEDS seeds, both
# shipped robots, the shipped sensor errors and a detector that also errs (misclassification 0.05,
# false positives 0.3 per frame, misses 0.1). Prints a Markdown table of ILM per frame and ILM +
# odometry EKF, position and heading RMSE, and their means over all logs (the table in
# docs/camera.md). Usage: tools/compare_point_weights.sh [SEEDS] (default 3; build first:
# deploy/build.sh). ILM_BIN=DIR takes the binaries from DIR instead of build/release/tools.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-3}
bin=${ILM_BIN:-build/release/tools}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
hard="--misclassification 0.05 --false-positives 0.3 --miss-rate 0.1"
field() { grep "$1" | grep -o "$2 RMSE [0-9.e+-]*" | cut -d' ' -f3; }
echo "| robot | trajectory | seed | ILM per frame: covariance | unit | heading cov. | unit | ILM + EKF: covariance | unit | heading cov. | unit |"
echo "|---|---|---|---|---|---|---|---|---|---|---|"
rows=()
for robot in adultsize kidsize; do
  for shape in rectangle c x zigzag random_walk; do
    for seed in $(seq 1 "$seeds"); do
      # shellcheck disable=SC2086
      "$bin/ilm-make-sample-log" --camera --robot "config/robot/$robot.yaml" --shape "$shape" --seed "$seed" \
        --laps 1 $hard --out "$tmp/log.jsonl"
      c=$("$bin/ilm-localize" "$tmp/log.jsonl" --robot "config/robot/$robot.yaml" 2>&1 >/dev/null)
      u=$("$bin/ilm-localize" "$tmp/log.jsonl" --robot "config/robot/$robot.yaml" --point-weights unit 2>&1 >/dev/null)
      row="$(echo "$c" | field "ILM per frame" position) $(echo "$u" | field "ILM per frame" position)"
      row="$row $(echo "$c" | field "ILM per frame" heading) $(echo "$u" | field "ILM per frame" heading)"
      row="$row $(echo "$c" | field EKF position) $(echo "$u" | field EKF position)"
      row="$row $(echo "$c" | field EKF heading) $(echo "$u" | field EKF heading)"
      rows+=("$row")
      # shellcheck disable=SC2086
      printf "| %s | %s | %s | %.3f m | %.3f m | %.2f deg | %.2f deg | %.3f m | %.3f m | %.2f deg | %.2f deg |\n" \
        "$robot" "$shape" "$seed" $row
    done
  done
done
printf '%s\n' "${rows[@]}" | awk '{ for (i = 1; i <= NF; ++i) s[i] += $i; n++ }
  END { printf "| **mean of %d logs** | | | **%.3f m** | **%.3f m** | **%.2f deg** | **%.2f deg** | **%.3f m** | **%.3f m** | **%.2f deg** | **%.2f deg** |\n", n, s[1]/n, s[2]/n, s[3]/n, s[4]/n, s[5]/n, s[6]/n, s[7]/n, s[8]/n }'
