find_package(CLI11 REQUIRED)
file(GLOB SERVOPNEU_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
if(NOT SERVOPNEU_APP_SOURCES OR NOT TARGET servopneu::sim)
  return()
endif()
# `servopneu`: every command but serve, linked without the host I/O libraries (libmodbus,
# cpp-httplib and through it OpenSSL, brotli, zlib), whose loading and initialization were
# most of a short `servopneu run`'s start-up.
add_executable(servopneu ${SERVOPNEU_APP_SOURCES})
target_include_directories(servopneu PRIVATE ${SERVOPNEU_ROOT_apps})
target_link_libraries(servopneu PRIVATE servopneu::sim CLI11::CLI11 servopneu_warnings)
# A `servopneu run` is a short process: the C++ runtime linked into it (libstdc++ and
# libgcc's unwinder, GCC's documented -static-lib* options; glibc stays shared) spares the
# dynamic loader the relocation of libstdc++.so's symbols at every start (docs/twin.md,
# whole process). Off for packagers who want every C++ program on the shared runtime; the
# long-running servopneu-serve and the Python module always use the shared one.
option(SERVOPNEU_STATIC_CXX_RUNTIME "Link the servopneu CLI with -static-libstdc++ -static-libgcc" ON)
if(SERVOPNEU_STATIC_CXX_RUNTIME AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  target_link_options(servopneu PRIVATE -static-libstdc++ -static-libgcc)
endif()

# `servopneu-serve`: `servopneu serve` execs it from the same folder (serve_handover.cpp).
if(TARGET servopneu::modbus AND TARGET servopneu::web)
  add_executable(servopneu-serve ${CMAKE_CURRENT_SOURCE_DIR}/serve/main.cpp
                                 ${CMAKE_CURRENT_SOURCE_DIR}/serve/cmd_serve.cpp)
  target_include_directories(servopneu-serve PRIVATE ${SERVOPNEU_ROOT_apps})
  target_link_libraries(servopneu-serve PRIVATE servopneu::sim servopneu::modbus servopneu::web
                                                CLI11::CLI11 servopneu_warnings)
  # Building servopneu builds what its serve command runs.
  add_dependencies(servopneu servopneu-serve)
endif()
