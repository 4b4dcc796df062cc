file(GLOB SERVOPNEU_PLANT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(servopneu_plant STATIC ${SERVOPNEU_PLANT_SOURCES})
target_include_directories(servopneu_plant PUBLIC ${SERVOPNEU_ROOT_plant})
target_link_libraries(servopneu_plant PRIVATE servopneu_warnings)
add_library(servopneu::plant ALIAS servopneu_plant)
# Every header on its own, with nothing but plant/ to include (cmake/layers.cmake).
servopneu_header_check(plant ${PROJECT_SOURCE_DIR}/plant/*.hpp)
