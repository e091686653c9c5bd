#!/usr/bin/env bash
# Installs the Debian 12 packages Capriccio needs to build, test and run, and only those that are
# missing. Runs apt-get directly as root, or through sudo otherwise.
set -euo pipefail
packages=(
    build-essential cmake ninja-build pkg-config git clang-format
    libopenimageio-dev openimageio-tools libopenexr-dev libimath-dev
    libglm-dev nlohmann-json3-dev libcli11-dev libfmt-dev
    libgtest-dev libgmock-dev libbenchmark-dev libopencv-imgproc-dev
    libglfw3-dev libimgui-dev libstb-dev libgl-dev
    xvfb xauth libgl1-mesa-dri xdotool
    libassimp-dev libusb-1.0-0-dev blender clang libclang-rt-14-dev
    python3 gnuplot-nox
)
missing=()
for p in "${packages[@]}"; do
    dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
    echo "install-deps: all ${#packages[@]} packages present"
    exit 0
fi
echo "install-deps: installing ${missing[*]}"
sudo=""
[ "$(id -u)" -eq 0 ] || sudo="sudo"
$sudo apt-get update -qq
DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
