# Installs the Debian packages gust needs, only those missing (a second run installs nothing).
# Sourced by scripts/test and scripts/demo. GUST_DEPS selects the set: "physics" (no GL at all)
# or "all" (the default).

gust_packages_physics=(
  cmake ninja-build g++ pkg-config ccache
  libtomlplusplus-dev libcli11-dev catch2
  python3-dev pybind11-dev python3-numpy python3-pytest
)
gust_packages_render=(
  libglm-dev libstb-dev libepoxy-dev libegl-dev libegl-mesa0 libgl1-mesa-dri
  libosmesa6 libsdl2-dev libdeflate-dev nlohmann-json3-dev
  libavcodec-dev libavformat-dev libavutil-dev libswscale-dev
)
gust_packages_bench=(
  libbenchmark-dev libboost-dev libeigen3-dev gnuplot-nox
)

gust_install_deps() {
  local want=("${gust_packages_physics[@]}")
  if [ "${GUST_DEPS:-all}" = all ]; then
    want+=("${gust_packages_render[@]}" "${gust_packages_bench[@]}")
  fi
  local missing=()
  local p
  for p in "${want[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
      missing+=("$p")
    fi
  done
  if [ ${#missing[@]} -eq 0 ]; then
    return 0
  fi
  echo "scripts: installing missing Debian packages: ${missing[*]}"
  local sudo=()
  [ "$(id -u)" -ne 0 ] && sudo=(sudo)
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
}

# CMake arguments that compile through ccache, which the scripts' trees share (their cache is
# ~/.cache/ccache): the physics-only tree of scripts/test-physics-only compiles most of what
# scripts/test compiled with the same flags (the libraries, the kernels, most tests; not the
# files whose defines name their build tree). Paths are hashed relative to the checkout, so a
# tree under another name hits the cache too. Without ccache, or without a cache directory it
# can write, the trees compile directly.
gust_compiler_launcher() {
  command -v ccache >/dev/null || return 0
  local dir
  dir=$(ccache --get-config cache_dir 2>/dev/null) || return 0
  { mkdir -p "$dir" && [ -w "$dir" ]; } 2>/dev/null || return 0
  echo "-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache"
}
export CCACHE_BASEDIR=${CCACHE_BASEDIR:-$PWD}
export CCACHE_NOHASHDIR=${CCACHE_NOHASHDIR:-1}
