# The check behind scripts/test-physics-only: which GL, EGL, GLX, OSMesa, GBM, SDL or epoxy
# libraries a set of executables links, directly or through another library (ldd resolves the
# whole tree). Sourced; gust_gl_libraries FILE... prints "FILE: LIBRARY" for each one found.
gust_gl_pattern='lib(GL|GLX|GLdispatch|OpenGL|EGL|OSMesa|gbm|epoxy|SDL2)[-.]'

gust_gl_libraries() {
  local f
  for f in "$@"; do
    ldd "$f" | awk '{print $1}' | { grep -E "$gust_gl_pattern" || true; } | sed "s|^|$f: |"
  done
}
