// The desk physics module's build stamp (engine/core/module.h); its factory,
// rulelab_desk_physics_create, is in physics.cpp.
#define RULELAB_MODULE_EXPORT extern "C" __attribute__((visibility("default")))

RULELAB_MODULE_EXPORT const char* rulelab_module_build() { return RULELAB_MODULE_BUILD; }
