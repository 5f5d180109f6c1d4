# Flags every gust target gets. -ffp-contract=off keeps a*b+c from being fused into an FMA on
# some targets and not others: the determinism contract (docs/determinism.md) depends on it.
add_library(gust_flags INTERFACE)
target_compile_options(gust_flags INTERFACE
  $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-Wall -Wextra -Wpedantic -ffp-contract=off -fno-math-errno>
  # Clang cannot always honour the kernels' vectorisation hints (below -O2, never) and warns at
  # every such loop.
  $<$<COMPILE_LANG_AND_ID:CXX,Clang>:-Wno-pass-failed>)
if(GUST_VALIDATE)
  target_compile_definitions(gust_flags INTERFACE GUST_VALIDATE=1)
endif()
if(GUST_SANITIZE)
  target_compile_options(gust_flags INTERFACE
    -fsanitize=address,undefined,float-divide-by-zero -fno-sanitize-recover=all -fno-omit-frame-pointer)
  target_link_options(gust_flags INTERFACE -fsanitize=address,undefined,float-divide-by-zero)
endif()
