#!/usr/bin/env bash
# Filters `cmake --build` output to one progress line per 10 % step and every warning or
# error, so a 10-minute build shows that it moves without printing each file.
# Usage: deploy/build.sh default | deploy/build-progress.sh
awk '
  /^\[ *[0-9]+%\]/ { p = substr($0, 2, index($0, "%") - 2) + 0
                     if (p >= last + 10 || (p == 100 && last < 100)) {
                       last = p - p % 10; printf "build: %3d %%\n", p; fflush() }
                     next }
  /warning:|error:|Error / { print; fflush() }
' last=-10
