# server/: the HTTP service (routes, sessions, jobs, experiments, pictures, events, metrics,
# SQLite persistence).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
pkg_check_modules(SQLITE REQUIRED IMPORTED_TARGET sqlite3)
add_library(rulelab_server
  app.cpp
  routes.cpp
  http.cpp
  service_handlers.cpp
  session_handlers.cpp
  picture_handlers.cpp
  experiment_handlers.cpp
  session_registry.cpp
  session.cpp
  jobs.cpp
  experiments.cpp
  pictures.cpp
  events.cpp
  metrics.cpp
  static_files.cpp
  store.cpp
)
target_include_directories(rulelab_server PUBLIC ${PROJECT_SOURCE_DIR})
# cpp-httplib is not header-only in Debian: compile with its flags and link the library, or
# the Request/Client layouts differ from the library's.
target_link_libraries(rulelab_server PUBLIC rulelab_api rulelab_engine PkgConfig::HTTPLIB PRIVATE rulelab_render PkgConfig::SQLITE)
