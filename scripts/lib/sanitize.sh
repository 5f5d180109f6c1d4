# The sanitizer tree that scripts/test-sanitize and scripts/fuzz share: Clang, ASan and UBSan
# (GUST_SANITIZE), the libFuzzer targets (GUST_FUZZ), -O1 with assertions on (a Debug build with
# its flags replaced; -O0 would make the long determinism runs several times slower, and the
# committed state hashes must hold at -O1 under Clang too). Sourced; needs scripts/lib/deps.sh.
#   gust_configure_sanitized BUILD [CMAKE ARGS...]

gust_packages_physics+=(clang libclang-rt-dev)

gust_configure_sanitized() {
  local build=$1
  shift
  CC=clang CXX=clang++ cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Debug \
    -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" -DCMAKE_C_FLAGS_DEBUG="-O1 -g1" -DGUST_SANITIZE=ON \
    -DGUST_FUZZ=ON -DGUST_VALIDATE=ON -DGUST_TEST_TIMEOUT=1500 $(gust_compiler_launcher) "$@"
}
