#!/usr/bin/env bash
# Installs exactly the Debian 12 packages the build needs, and only those that are missing.
# Idempotent: a second run installs nothing and takes well under a second.
set -euo pipefail

# Build tools and the libraries the layered targets link (see CMakeLists.txt):
#   core      -> Eigen
#   config    -> yaml-cpp
#   tools     -> nlohmann-json, CLI11, spdlog
#   tests     -> GoogleTest/GoogleMock, Google Benchmark
#   services  -> Fast DDS (fastrtps, fastcdr, fastddsgen), OpenCV (monitor figures),
#                OpenSSL and tinyxml2 (DDS-Security file checks; openssl and python3-yaml for make-certs.sh)
#   tests     -> iproute2 and iptables (the two-host tests' network namespaces and packet loss)
#   tools     -> Eclipse Cyclone DDS (cyclonedds-dev: ilm-cyclone-echo, another vendor reading the topics;
#                cyclonedds-tools: its IDL compiler idlc, which cyclonedds-dev only recommends)
#   tests     -> clang-format and git (the format test checks every file git lists)
#   tests     -> pytest and Pillow (the tools tests, tests/tools/: pytest runs them, Pillow reads the figures)
#   mcap      -> zlib (the MCAP format's CRC-32), libzstd and liblz4 (reading chunks other writers compress)
#   ros       -> python3-rosidl (rosidl's .msg parser: idl/ros/generate_ros_types.py makes the ROS 2 types of
#                ilm-ros-bridge from the public .msg files; Debian 12 has no ROS 2 itself)
#   tests     -> Node.js and npm, then the npm packages of tools/mcap-check (package-lock.json): the MCAP
#                project's own reader, @mcap/core, checks our MCAP files. npm only when its command is
#                missing (NodeSource's nodejs, found on some machines, brings its own and conflicts with
#                Debian's npm package).
#   web       -> websocketpp and standalone Asio (header-only: common/web, the monitor's live view)
#   tests     -> chromium (headless, driven by puppeteer-core of tools/web-check: the live view's test opens
#                the page in a real browser)
# Checked by .ci/run after the build: deploy/check-setup-packages lists every package the build found
# that this list does not install (a machine used before may hold packages a fresh Debian 12 lacks).
PACKAGES=(
  cmake ninja-build g++
  libeigen3-dev
  libyaml-cpp-dev
  libspdlog-dev libfmt-dev
  nlohmann-json3-dev
  libcli11-dev
  libgtest-dev libgmock-dev
  libbenchmark-dev
  libfastrtps-dev libfastcdr-dev fastddsgen
  libopencv-dev
  libssl-dev openssl
  libtinyxml2-dev
  python3 python3-yaml
  iproute2 iptables
  cyclonedds-dev cyclonedds-tools
  clang-format git
  python3-pytest python3-pil
  zlib1g-dev libzstd-dev liblz4-dev
  python3-rosidl
  libwebsocketpp-dev libasio-dev
  nodejs chromium
)
command -v npm >/dev/null 2>&1 || PACKAGES+=(npm)

missing=()
for pkg in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$pkg" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$pkg")
  fi
done

# The npm packages the tests run (tools/mcap-check/package-lock.json), once Node.js is there.
install_npm_packages() {
  local root dir
  root="$(cd "$(dirname "$0")/.." && pwd)"
  for dir in "$root/tools/mcap-check" "$root/tools/web-check"; do
    # Again whenever a package of package.json is missing (a checkout that added one to the lock file).
    if ! node -e 'const fs = require("fs"), dir = process.argv[1];
      const deps = Object.keys(JSON.parse(fs.readFileSync(dir + "/package.json")).dependencies);
      process.exit(deps.every((d) => fs.existsSync(dir + "/node_modules/" + d + "/package.json")) ? 0 : 1)' "$dir"; then
      echo "setup: npm ci in $dir"
      npm ci --prefix "$dir" --no-audit --no-fund
    fi
  done
}

if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages present"
  install_npm_packages
  exit 0
fi

echo "setup: installing ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  SUDO=sudo
else
  SUDO=
fi
export DEBIAN_FRONTEND=noninteractive
# Retry once after refreshing the package lists: a fresh machine may have stale or empty lists.
if ! $SUDO apt-get install -y --no-install-recommends "${missing[@]}"; then
  $SUDO apt-get update
  $SUDO apt-get install -y --no-install-recommends "${missing[@]}"
fi
install_npm_packages
echo "setup: done"
