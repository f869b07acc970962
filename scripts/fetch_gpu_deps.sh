#!/usr/bin/env bash
# Downloads (does not install) the Debian packages that the device machine
# lacks into .deps/, which scripts/gpu_check.sh unpacks there. Run it here,
# then pass carry=[".deps"] to the device tool; .deps/ is not committed.
set -euo pipefail
cd "$(dirname "$0")/.."
grep -qx '/.deps/' .git/info/exclude 2>/dev/null || echo '/.deps/' >> .git/info/exclude
mkdir -p .deps && cd .deps
apt-get download libeigen3-dev catch2 libbenchmark-dev libbenchmark1debian libtinyobjloader-dev \
  libtinyobjloader2rc10 libcli11-dev libtinygltf-dev libtinygltf2d libstb0 nlohmann-json3-dev
ls
