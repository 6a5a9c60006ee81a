#!/usr/bin/env bash
# Installs the Debian 12 packages shadelab builds and tests with. Idempotent: installs only what is
# missing, so a second run costs a few dpkg queries. Uses sudo when not root.
set -euo pipefail

packages=(
  build-essential cmake pkg-config
  libimgui-dev libglfw3-dev libglm-dev libopenmesh-dev libstb-dev nlohmann-json3-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  xvfb xauth libegl-dev libegl-mesa0 libgl1-mesa-dri
  clang libclang-rt-14-dev ccache
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]} == 0)); then
  echo "setup: all ${#packages[@]} packages present"
  exit 0
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt_install() { $SUDO apt-get -o DPkg::Lock::Timeout=600 install -y --no-install-recommends "${missing[@]}"; }
if ! apt_install; then
  echo "setup: install failed; refreshing package lists and trying again"
  $SUDO apt-get -o DPkg::Lock::Timeout=600 update
  apt_install
fi
