find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED tomlplusplus)
# toml++ from Debian's headers, its implementation compiled into this library once
# (toml_library.cpp) rather than linked as libtomlplusplus.so: one shared library less to
# load and relocate at every start of the CLI (docs/twin.md, whole process).
add_library(servopneu_tomlpp INTERFACE)
target_include_directories(servopneu_tomlpp SYSTEM INTERFACE ${TOMLPP_INCLUDE_DIRS})
target_compile_definitions(servopneu_tomlpp INTERFACE TOML_HEADER_ONLY=0 TOML_SHARED_LIB=0)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB SERVOPNEU_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
if(NOT SERVOPNEU_SIM_SOURCES)
  return()
endif()
add_library(servopneu_sim STATIC ${SERVOPNEU_SIM_SOURCES})
target_include_directories(servopneu_sim PUBLIC ${SERVOPNEU_ROOT_sim})
target_link_libraries(servopneu_sim PUBLIC servopneu::plant servopneu::firmware servopneu_tomlpp
                                           nlohmann_json::nlohmann_json
                                    PRIVATE servopneu_warnings)
add_library(servopneu::sim ALIAS servopneu_sim)
