#!/usr/bin/env bash
# Writes the systemd units of deploy/systemd/ from the deployments they come from
# (config/deploy/robot.yaml -> ilm-robot.target and its services, config/deploy/laptop.yaml ->
# ilm-laptop.target and its), with ilm-launch --emit-systemd. Run it after changing either file
# and commit the units with it; with --check it writes nothing and fails when a checked-in unit
# differs from what the deployments give, or is not given by them (a ctest runs that check).
#
#   deploy/systemd/generate.sh [--check] [--launch PATH] [--checkout DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
check=0
launch=build/release/tools/ilm-launch
checkout=/opt/ilm
while [ $# -gt 0 ]; do
  case "$1" in
    --check) check=1 ;;
    --launch) launch="$2"; shift ;;
    --checkout) checkout="$2"; shift ;;
    *) echo "usage: $0 [--check] [--launch PATH] [--checkout DIR]" >&2; exit 2 ;;
  esac
  shift
done
deployments=(config/deploy/robot.yaml config/deploy/laptop.yaml)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir "$work/all"
for deployment in "${deployments[@]}"; do
  name=$(basename "$deployment" .yaml)
  "$launch" "$deployment" --emit-systemd "$work/$name" --checkout "$checkout" >/dev/null
  for unit in "$work/$name"/*; do
    if [ -e "$work/all/$(basename "$unit")" ]; then
      echo "$(basename "$unit"): given by two deployments" >&2
      exit 1
    fi
    cp "$unit" "$work/all/"
  done
done
if [ "$check" = 0 ]; then
  rm -f deploy/systemd/*.service deploy/systemd/*.target
  cp "$work/all"/* deploy/systemd/
  echo "wrote the units of ${deployments[*]} into deploy/systemd/"
  exit 0
fi
status=0
for unit in deploy/systemd/*.service deploy/systemd/*.target; do
  [ -e "$work/all/$(basename "$unit")" ] || { echo "$unit: no deployment gives this unit" >&2; status=1; }
done
for unit in "$work/all"/*; do
  name=deploy/systemd/$(basename "$unit")
  if [ ! -e "$name" ]; then
    echo "$name: missing (run deploy/systemd/generate.sh)" >&2
    status=1
  elif ! diff -u "$name" "$unit" >&2; then
    echo "$name: differs from what ${deployments[*]} give (run deploy/systemd/generate.sh)" >&2
    status=1
  fi
done
[ "$status" = 0 ] && echo "deploy/systemd/ matches ${deployments[*]}"
exit "$status"
