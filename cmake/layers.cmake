# The layers, enforced when linking (docs/architecture.md, "Folders, targets and what each may use").
#
# rulelab_layer(<target> [USES <target>...] [PRIVATE <target>...]) says what the library of one
# source folder links: USES, the layers (and libraries) its public headers need; PRIVATE, what
# only its sources need. A static library links nothing by itself, so a call into a layer the
# folder may not use would still link as long as some program happened to link both. With
# RULELAB_CHECK_LAYERS (on with the tests), each library's objects are therefore also linked into
# a shared object of their own, <target>_layer_check, with exactly what the folder may use and
# -z defs: a call of a non-inline function of any other layer fails that link and names the
# symbol. Header-only code would still compile: tests/layers/include_check.py checks every
# #include against the same table.
#
# rulelab_layer_library(<target> SOURCES <file>... [USES ...] [PRIVATE ...]): a static library
# of those sources, then rulelab_layer.
option(RULELAB_CHECK_LAYERS "Link each layer alone to prove it uses only what it may" ${RULELAB_BUILD_TESTS})
if(RULELAB_CHECK_LAYERS)
  # Part of `all`; the main job (`ninja rulelab`, tools/run.sh) does not build them.
  add_custom_target(rulelab_layer_checks ALL)
endif()

function(rulelab_layer name)
  cmake_parse_arguments(L "" "" "USES;PRIVATE" ${ARGN})
  target_include_directories(${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(${name} PUBLIC ${L_USES} PRIVATE ${L_PRIVATE})
  if(RULELAB_CHECK_LAYERS)
    add_library(${name}_layer_check SHARED EXCLUDE_FROM_ALL $<TARGET_OBJECTS:${name}>)
    target_link_libraries(${name}_layer_check PRIVATE ${L_USES} ${L_PRIVATE})
    target_link_options(${name}_layer_check PRIVATE -Wl,-z,defs)
    set_target_properties(${name}_layer_check PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/layer_check)
    add_dependencies(rulelab_layer_checks ${name}_layer_check)
  endif()
endfunction()

function(rulelab_layer_library name)
  cmake_parse_arguments(L "" "" "SOURCES;USES;PRIVATE" ${ARGN})
  add_library(${name} STATIC ${L_SOURCES})
  rulelab_layer(${name} USES ${L_USES} PRIVATE ${L_PRIVATE})
endfunction()
