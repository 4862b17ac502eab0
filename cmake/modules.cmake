# Modules: shared objects that the rulelab program opens at first use (engine/core/module.h).
#
# The build stamp every module and the loader are compiled with: a module whose stamp differs
# from the program's is refused, never called.
set(RULELAB_MODULE_BUILD
    "rulelab ${PROJECT_VERSION}, ${CMAKE_BUILD_TYPE}, ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}")

# rulelab_module_stamp(<source>...): compile these sources (of the current directory) with
# RULELAB_MODULE_BUILD defined.
function(rulelab_module_stamp)
  set_property(SOURCE ${ARGN} APPEND PROPERTY COMPILE_DEFINITIONS "RULELAB_MODULE_BUILD=\"${RULELAB_MODULE_BUILD}\"")
endfunction()

# rulelab_module(<target> FILE <name> SOURCES <entry.cpp>... LINKS <library>...): a module
# named lib<name>.so in the program's directory (where ModulePath looks). Hidden visibility and
# --exclude-libs: it exports its C entry points and nothing else, so its copies of the engine's
# code are never mixed with the program's; -z defs: everything it calls is linked.
# The rulelab program depends on every module, so `ninja rulelab` builds them.
function(rulelab_module name)
  cmake_parse_arguments(M "" "FILE" "SOURCES;LINKS" ${ARGN})
  add_library(${name} MODULE ${M_SOURCES})
  rulelab_module_stamp(${M_SOURCES})
  target_link_libraries(${name} PRIVATE ${M_LINKS})
  target_link_options(${name} PRIVATE -Wl,--exclude-libs,ALL -Wl,-z,defs)
  set_target_properties(${name} PROPERTIES
    OUTPUT_NAME ${M_FILE}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/cli)
  set_property(GLOBAL APPEND PROPERTY RULELAB_MODULES ${name})
endfunction()
