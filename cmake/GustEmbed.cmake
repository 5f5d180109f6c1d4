# gust_embed_text(<target> <header> <namespace> FILES <file relative to the source root>...)
# Generates <header> (in the target's build tree) holding every file's text, so that the
# program carries its shaders and demo scenes and runs from any directory:
#
#     namespace <namespace> {
#     struct EmbeddedText { std::string_view path; std::string_view text; };
#     inline constexpr EmbeddedText kParticleVert{"shaders/particle.vert", R"gust_embed(...)gust_embed"};
#     inline constexpr EmbeddedText kAll[] = {kParticleVert, ...};   // in the order given
#     }
#
# The constant's name is the file name in CamelCase with a k. The header is rewritten only when
# its content changes, so an unchanged file recompiles nothing.
#
# gust_embed_bytes(<target> <header> <namespace> FILES <file>...) is the same for binary files
# (the demos' textures): each file is a byte array,
#
#     struct EmbeddedBytes { std::string_view path; std::span<const std::uint8_t> bytes; };
#     inline constexpr std::uint8_t kSmokeFlipbookPngBytes[] = {0x89, 0x50, ...};
#     inline constexpr EmbeddedBytes kSmokeFlipbookPng{"assets/scenes/smoke_flipbook.png", ...};
set(GUST_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/GustEmbedScript.cmake)

function(gust_embed_text target header namespace)
  _gust_embed(text ${target} ${header} ${namespace} ${ARGN})
endfunction()

function(gust_embed_bytes target header namespace)
  _gust_embed(bytes ${target} ${header} ${namespace} ${ARGN})
endfunction()

function(_gust_embed mode target header namespace)
  cmake_parse_arguments(ARG "" "" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/${header})
  list(TRANSFORM ARG_FILES PREPEND ${PROJECT_SOURCE_DIR}/ OUTPUT_VARIABLE paths)
  # A list cannot cross the command line with its semicolons; the script splits on "|".
  list(JOIN ARG_FILES "|" files_arg)
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DMODE=${mode} -DOUT=${out} -DNAMESPACE=${namespace}
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            "-DFILES=${files_arg}" -P ${GUST_EMBED_SCRIPT}
    DEPENDS ${paths} ${GUST_EMBED_SCRIPT}
    COMMENT "Embedding ${header}" VERBATIM)
  target_sources(${target} PRIVATE ${out})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endfunction()
