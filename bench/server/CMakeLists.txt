# The server load benchmark (a plain program): see docs/benchmarks.md.
pkg_check_modules(HTTPLIB_BENCH REQUIRED IMPORTED_TARGET cpp-httplib)
add_executable(server_load load.cpp)
target_link_libraries(server_load PRIVATE PkgConfig::HTTPLIB_BENCH Threads::Threads)
