# gust_embed_text(<target> <header> <namespace> FILES <file>...)
# Generates <header> in the target's build directory with every file's text as a
# std::string_view, so that the program runs from any directory:
#     namespace <namespace> { struct EmbeddedText { std::string_view name, text; };
#                             inline constexpr EmbeddedText kTexts[] = {{"fountain", R"..."}, ...}; }
# `name` is the file name without its extension. Regenerated when a file changes.
set(GUST_EMBED_SCRIPT ${CMAKE_CURRENT_LIST_DIR}/GustEmbedScript.cmake)

function(gust_embed_text target header namespace)
  cmake_parse_arguments(ARG "" "" "FILES" ${ARGN})
  set(out ${CMAKE_CURRENT_BINARY_DIR}/generated/${header})
  add_custom_command(OUTPUT ${out}
    COMMAND ${CMAKE_COMMAND} -DOUT=${out} -DNAMESPACE=${namespace} "-DFILES=${ARG_FILES}"
            -P ${GUST_EMBED_SCRIPT}
    DEPENDS ${ARG_FILES} ${GUST_EMBED_SCRIPT}
    COMMENT "Embedding ${header}" VERBATIM)
  target_sources(${target} PRIVATE ${out})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
endfunction()
