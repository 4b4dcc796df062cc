# Each layer's include root keeps out the folders above it (cmake/layers.cmake): every test
# here compiles one #include a layer may not have and passes only when the compiler says
# the header is not there. The allowed includes are proven by the build itself (the
# libraries and servopneu_header_check_* compile).
servopneu_forbidden_include(firmware sim/scenario.hpp)
servopneu_forbidden_include(firmware plant/axis_model.hpp)
servopneu_forbidden_include(firmware io/modbus/pdu.hpp)
servopneu_forbidden_include(plant firmware/hal.hpp)
servopneu_forbidden_include(plant sim/scenario.hpp)
servopneu_forbidden_include(plant io/modbus/pdu.hpp)
servopneu_forbidden_include(sim io/modbus/pdu.hpp)
servopneu_forbidden_include(sim apps/servopneu/commands.hpp)
servopneu_forbidden_include(io apps/servopneu/commands.hpp)
