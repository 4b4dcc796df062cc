# The operating window (docs/operating-window.md): HTTP + server-sent events on
# cpp-httplib (Debian libcpp-httplib-dev), plain HTTP only.
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
# Debian builds cpp-httplib as a shared library (the header declares, libcpp-httplib0.11
# defines; with OpenSSL and zlib as Debian configured it).
find_package(PkgConfig REQUIRED)
# GLOBAL: the tests link it too (an HTTP client against the server).
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
if(NOT TARGET servopneu::modbus)
  return()
endif()
add_library(servopneu_web STATIC
  operating_window_server.cpp
  parameter_backup.cpp
  request_guard.cpp
  sample_format.cpp
  sample_history.cpp
  step_metrics.cpp
  unit_link.cpp
  unit_link_commissioning.cpp)
target_include_directories(servopneu_web PUBLIC ${SERVOPNEU_ROOT_io})
# The built page (scripts/build-web.sh) in the source tree: `serve` finds it without options.
target_compile_definitions(servopneu_web PRIVATE
                           SERVOPNEU_WEB_DIST_DIR="${PROJECT_SOURCE_DIR}/web/dist")
# servopneu::sim for the project's metric definitions (sim/metrics, docs/metrics.md).
target_link_libraries(servopneu_web PUBLIC servopneu::modbus servopneu::sim Threads::Threads
                                    PRIVATE PkgConfig::CPP_HTTPLIB nlohmann_json::nlohmann_json
                                            servopneu_warnings)
add_library(servopneu::web ALIAS servopneu_web)

