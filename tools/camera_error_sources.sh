#!/usr/bin/env bash
# Which sensor error dominates a camera robot's localization error: camera-mode logs
# (ilm-make-sample-log --camera, docs/camera.md) of the AdultSize robot simulated with each of its
# robot file's errors alone (pixel noise, IMU tilt, head encoders), with all of them and with none,
# every trajectory, seeds 1 to SEEDS, a detector that makes no other mistake; each localized with
# the shipped robot file (the localizer assumes the shipped sigmas in every case). Prints a Markdown
# table of the mean position and heading RMSE over the logs, ILM per frame and ILM + odometry EKF
# (the table in docs/camera.md). Usage: tools/camera_error_sources.sh [SEEDS] (default 2; build
# first). ILM_BIN=DIR takes the binaries from DIR instead of build/release/tools.
set -euo pipefail
cd "$(dirname "$0")/.."
seeds=${1:-2}
bin=${ILM_BIN:-build/release/tools}
robot=config/robot/adultsize.yaml
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
field() { grep "$1" | grep -o "$2 RMSE [0-9.e+-]*" | cut -d' ' -f3; }
echo "| simulated errors | ILM per frame | heading | ILM + EKF | heading |"
echo "|---|---|---|---|---|"
for variant in none pixel tilt encoders all; do
  case $variant in
    none) errors="pixel_sigma: 0, imu_tilt_sigma_deg: 0, head_yaw_sigma_deg: 0, head_pitch_sigma_deg: 0" ;;
    pixel) errors="pixel_sigma: 1.5, imu_tilt_sigma_deg: 0, head_yaw_sigma_deg: 0, head_pitch_sigma_deg: 0" ;;
    tilt) errors="pixel_sigma: 0, imu_tilt_sigma_deg: 0.5, head_yaw_sigma_deg: 0, head_pitch_sigma_deg: 0" ;;
    encoders) errors="pixel_sigma: 0, imu_tilt_sigma_deg: 0, head_yaw_sigma_deg: 0.3, head_pitch_sigma_deg: 0.3" ;;
    all) errors="pixel_sigma: 1.5, imu_tilt_sigma_deg: 0.5, head_yaw_sigma_deg: 0.3, head_pitch_sigma_deg: 0.3" ;;
  esac
  # The shipped file with its errors: section replaced.
  sed '/^errors:/,/^projection:/{/^projection:/!d}' "$robot" > "$tmp/robot.yaml"
  echo "errors: {$errors}" >> "$tmp/robot.yaml"
  rows=()
  for shape in rectangle c x zigzag random_walk; do
    for seed in $(seq 1 "$seeds"); do
      "$bin/ilm-make-sample-log" --camera --robot "$tmp/robot.yaml" --shape "$shape" --seed "$seed" --laps 1 \
        --out "$tmp/log.jsonl"
      s=$("$bin/ilm-localize" "$tmp/log.jsonl" --robot "$robot" 2>&1 >/dev/null)
      rows+=("$(echo "$s" | field "ILM per frame" position) $(echo "$s" | field "ILM per frame" heading) $(echo "$s" | field EKF position) $(echo "$s" | field EKF heading)")
    done
  done
  printf '%s\n' "${rows[@]}" | awk -v name="$variant" '{ for (i = 1; i <= NF; ++i) s[i] += $i; n++ }
    END { printf "| %s | %.3f m | %.2f deg | %.3f m | %.2f deg |\n", name, s[1]/n, s[2]/n, s[3]/n, s[4]/n }'
done
