# Host links: Modbus TCP/RTU (io/modbus) and the operating window (io/web).
foreach(part modbus web)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()
