find_package(PkgConfig REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(nlohmann_json 3 REQUIRED)
file(GLOB SERVOPNEU_SIM_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/report/*.cpp)
if(NOT SERVOPNEU_SIM_SOURCES)
  return()
endif()
add_library(servopneu_sim STATIC ${SERVOPNEU_SIM_SOURCES})
target_include_directories(servopneu_sim PUBLIC ${SERVOPNEU_ROOT_sim})
target_link_libraries(servopneu_sim PUBLIC servopneu::plant servopneu::firmware PkgConfig::TOMLPP
                                           nlohmann_json::nlohmann_json
                                    PRIVATE servopneu_warnings)
add_library(servopneu::sim ALIAS servopneu_sim)
