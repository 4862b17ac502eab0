# engine/core: Result/Error, the seeded generator, bit sets, tuples, thread priority, modules.
rulelab_layer_library(rulelab_core SOURCES result.cpp module.cpp USES Threads::Threads PRIVATE ${CMAKE_DL_LIBS})
rulelab_module_stamp(module.cpp)
