# Sourced by the scripts that write a results file (deploy/bench/results-<date>-<name>.md):
#   results_header "Title" "the command as run"
#   results_build_line BUILD_DIR     "- Build: <dir>, <build type> (<its CXX flags>)"
# prints the file's head: the command, the commit it was measured at (with a note when the
# working tree differs from it, naming the files), the host and the date. The caller prints the rest to stdout.
results_header() {
  local title="$1" command="$2" repo commit dirty="" changed
  repo="$(git rev-parse --show-toplevel 2>/dev/null || pwd)"
  commit="$(git -C "$repo" rev-parse --short HEAD 2>/dev/null || echo unknown)"
  changed="$(git -C "$repo" diff HEAD --name-only 2>/dev/null | paste -sd, - | sed 's/,/, /g')"
  [[ -z "$changed" ]] || dirty=" (the working tree differs from it in: $changed)"
  echo "# $title"
  echo
  echo "- Command: \`$command\`"
  echo "- Commit: \`$commit\`$dirty"
  echo "- Host: $(uname -sr), $(nproc) CPUs ($(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //')), load average $(cut -d' ' -f1-3 /proc/loadavg) at the start"
  echo "- Date: $(date -u +%F)"
}

results_build_line() {
  local build="$1" build_type flags
  build_type="$(sed -n 's/^CMAKE_BUILD_TYPE:[A-Z]*=//p' "$build/CMakeCache.txt")"
  flags="$(sed -n "s/^CMAKE_CXX_FLAGS_${build_type^^}:[A-Z]*=//p" "$build/CMakeCache.txt")"
  echo "- Build: $build, $build_type ($flags)"
}
