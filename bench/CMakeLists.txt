find_package(benchmark REQUIRED)
# Each bench/<name>_bench.cpp is its own program; they print figures, never assert time.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  # A bench names its layer in its first word: plant_*, firmware_*, others use sim.
  if(name MATCHES "^plant_")
    set(layer servopneu::plant)
  elseif(name MATCHES "^firmware_")
    set(layer servopneu::firmware)
  else()
    set(layer servopneu::sim)
  endif()
  if(NOT TARGET ${layer})
    continue()
  endif()
  # Benches see the whole tree (bench/ may time targets/cortex-m4's workloads).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  # Benches that load the repository's scenarios find them here.
  target_compile_definitions(${name} PRIVATE SERVOPNEU_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${layer} benchmark::benchmark servopneu_warnings)
endforeach()
