#!/usr/bin/env bash
# Run 18, short (for less than about 600 s of device time): racecheck on the
# cluster-path cases alone, one of them also at a cluster of 8 blocks, and
# the plain run of test_cuda that prints the cluster size granted; no
# memcheck (run 16 memchecked every case on the shipped code). Run from the
# repository root, beside run18.sh in .prebuilt.
RACECHECK_MATCH='cluster|fused|too large' MEMCHECK_MATCH='^$' TOTAL=${TOTAL:-140} LIMIT=${LIMIT:-130} \
  exec bash "$(dirname "$0")/run18.sh"
