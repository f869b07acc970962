#!/usr/bin/env bash
# Packs .prebuilt/NAME for run 74 into .prebuilt/pack/NAME.tgz (about a
# quarter of the size: the four builds unpacked would pass the 64 MiB that
# one call carries). In /work/main.
set -euo pipefail
mkdir -p .prebuilt/pack
for b in "$@"; do tar czf .prebuilt/pack/$b.tgz -C .prebuilt $b; done
ls -la .prebuilt/pack
