find_package(benchmark REQUIRED)
# Each bench/<name>_bench.cpp is its own program; they print figures, never assert time.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(source ${bench_sources})
  get_filename_component(name ${source} NAME_WE)
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE servopneu::sim benchmark::benchmark servopneu_warnings)
endforeach()
