# The sanitizer tree that scripts/test-sanitize and scripts/fuzz share (CMakePresets.json,
# sanitize): Clang, ASan and UBSan
# (GUST_SANITIZE), the libFuzzer targets (GUST_FUZZ), -O1 with assertions on (a Debug build with
# its flags replaced; -O0 would make the long determinism runs several times slower, and the
# committed state hashes must hold at -O1 under Clang too). Sourced; needs scripts/lib/deps.sh.
#   gust_configure_sanitized BUILD [CMAKE ARGS...]

# Clang, its libFuzzer, and what the PNG target compiles without the render library.
gust_packages_physics+=(clang libclang-rt-dev libstb-dev libdeflate-dev)

gust_configure_sanitized() {
  local build=$1
  shift
  # The compiler counts only at a tree's first configure: a tree configured with another compiler
  # (scripts/test-sanitize built with GCC before) is configured afresh.
  if [ -f "$build/CMakeCache.txt" ] &&
    ! grep -q '^CMAKE_CXX_COMPILER:[A-Z]*=.*clang++$' "$build/CMakeCache.txt"; then
    echo "scripts: $build was configured with another compiler; configuring it afresh with Clang" >&2
    rm -rf "$build/CMakeCache.txt" "$build/CMakeFiles"
  fi
  cmake --preset sanitize -B "$build" $(gust_compiler_launcher) "$@"
}
