# Host side of the PLC link: Modbus TCP/RTU server (libmodbus), the gateway the control
# tick calls, and the host's parameter store.
find_package(PkgConfig REQUIRED)
pkg_check_modules(LIBMODBUS REQUIRED IMPORTED_TARGET libmodbus)
find_package(Threads REQUIRED)
add_library(servopneu_modbus STATIC
  file_parameter_store.cpp
  modbus_server.cpp
  pdu.cpp
  persistence_worker.cpp
  register_mailbox.cpp)
target_include_directories(servopneu_modbus PUBLIC ${SERVOPNEU_ROOT_io})
target_link_libraries(servopneu_modbus PUBLIC servopneu::firmware PkgConfig::LIBMODBUS Threads::Threads
                                       PRIVATE servopneu_warnings)
add_library(servopneu::modbus ALIAS servopneu_modbus)
