#!/usr/bin/env bash
# Installs the Debian packages that tryon needs and that are missing. Safe to
# run any number of times: it installs nothing that is already there.
set -euo pipefail
packages=(cmake g++ make libeigen3-dev catch2 libbenchmark-dev libtinyobjloader-dev libcli11-dev libtinygltf-dev nlohmann-json3-dev libosmesa6-dev libstb-dev xz-utils)
[ "${TRYON_WITH_EMBREE:-1}" = 1 ] && packages+=(libembree-dev)
# Extra packages for one script (scripts/fuzz.sh: clang and its fuzzer runtime).
read -r -a extra <<< "${TRYON_EXTRA_PACKAGES:-}"
packages+=("${extra[@]}")
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -ne 0 ] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
fi
echo "setup: all packages present"
