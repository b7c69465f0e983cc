# The command-line contract of the project's shell scripts (docs/exit_codes.md), sourced by each:
# --help prints the script's usage block and exits 0, --version prints "NAME VERSION (REVISION)" as
# the executables do and exits 0; both before the script does anything else.
#   fsvf_usage FILE     FILE's header comment (after the #! line, up to the first other line), without "# "
#   fsvf_version NAME   the project's version (CMakeLists.txt) and the checkout's revision
fsvf_usage() { awk 'NR == 1 { next } /^#/ { sub(/^# ?/, ""); print; next } { exit }' "$1"; }
fsvf_version() {
  local root v r
  root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
  v=$(sed -n 's/^project([A-Za-z_0-9]* VERSION \([0-9.]*\).*/\1/p' "$root/CMakeLists.txt")
  r=$(git -C "$root" rev-parse --short HEAD 2>/dev/null) || r=unknown
  if [ "$r" != unknown ] && ! git -C "$root" diff --quiet HEAD -- 2>/dev/null; then r="$r-dirty"; fi
  echo "$1 ${v:-unknown} ($r)"
}
