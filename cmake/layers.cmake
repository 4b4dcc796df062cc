# The layers of docs/architecture.md, enforced by the compiler: each layer's targets see
# only an include root of their own, a folder in the build tree holding links to the
# top-level folders that layer may use, so that a forbidden #include does not compile:
#
#   firmware/  nothing but the C++ standard library (firmware/dictionary is part of it)
#   plant/     plant/ only: the physics twin knows nothing of the firmware
#   sim/       firmware/, plant/
#   io/        firmware/, sim/ (with plant/ only through sim's own headers), io/
#   apps/      everything
#   python/    firmware/, plant/, sim/ (the pybind11 module)
#
# firmware/ is header-only and compiled inside the upper layers' translation units, which
# see more; so every firmware header (and every plant header) is also compiled on its own
# with its layer's root (servopneu_header_check, part of the build), which proves each
# header self-contained as well. tests/ and bench/ see the whole tree.
set(SERVOPNEU_LAYER_ROOTS ${CMAKE_BINARY_DIR}/layer_roots)

# servopneu_layer_root(LAYER FOLDER...): creates the root of LAYER and sets
# SERVOPNEU_ROOT_<LAYER> to it.
function(servopneu_layer_root layer)
  set(root ${SERVOPNEU_LAYER_ROOTS}/${layer})
  file(MAKE_DIRECTORY ${root})
  # A link the layer no longer has goes (file(REMOVE) unlinks it; never a recursive
  # removal here, which could reach through a link into the sources).
  file(GLOB present RELATIVE ${root} LIST_DIRECTORIES true ${root}/*)
  foreach(entry ${present})
    if(IS_SYMLINK ${root}/${entry} AND NOT entry IN_LIST ARGN)
      file(REMOVE ${root}/${entry})
    endif()
  endforeach()
  foreach(folder ${ARGN})
    if(NOT IS_SYMLINK ${root}/${folder})
      file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${folder} ${root}/${folder} SYMBOLIC)
    endif()
  endforeach()
  set(SERVOPNEU_ROOT_${layer} ${root} PARENT_SCOPE)
endfunction()

servopneu_layer_root(firmware firmware)
servopneu_layer_root(plant plant)
servopneu_layer_root(sim firmware plant sim)
servopneu_layer_root(io firmware sim io)
servopneu_layer_root(apps firmware plant sim io apps)
# The Python module (python/): the simulation's layer and its own sources, no io/.
servopneu_layer_root(python firmware plant sim python)
# The cross-build's host replay (targets/cortex-m4): the firmware and its own sources.
servopneu_layer_root(targets firmware targets)

# servopneu_header_check(LAYER GLOB...): one translation unit per header matched, each
# including only that header, compiled with LAYER's root and the project's warnings.
function(servopneu_header_check layer)
  file(GLOB_RECURSE headers CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} ${ARGN})
  set(sources)
  foreach(header ${headers})
    string(MAKE_C_IDENTIFIER ${header} name)
    set(source ${CMAKE_BINARY_DIR}/header_check/${layer}/${name}.cpp)
    file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n" @ONLY)
    list(APPEND sources ${source})
  endforeach()
  if(sources)
    add_library(servopneu_header_check_${layer} OBJECT ${sources})
    target_include_directories(servopneu_header_check_${layer} PRIVATE ${SERVOPNEU_ROOT_${layer}})
    target_link_libraries(servopneu_header_check_${layer} PRIVATE servopneu_warnings)
  endif()
endfunction()

# servopneu_forbidden_include(LAYER HEADER): a ctest test that includes HEADER with LAYER's
# root and passes only when the compiler reports HEADER as not found, i.e. when the root
# keeps that layer from seeing HEADER's folder.
function(servopneu_forbidden_include layer header)
  string(MAKE_C_IDENTIFIER "${layer}_includes_${header}" name)
  set(source ${CMAKE_BINARY_DIR}/forbidden_include/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include \"${header}\"\n" @ONLY)
  add_library(servopneu_forbidden_${name} OBJECT EXCLUDE_FROM_ALL ${source})
  target_include_directories(servopneu_forbidden_${name} PRIVATE ${SERVOPNEU_ROOT_${layer}})
  add_test(NAME layering.${layer}_may_not_include_${header}
           COMMAND ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR} --target
                   servopneu_forbidden_${name})
  string(REPLACE "." "\\." header_regex "${header}")
  set_tests_properties(layering.${layer}_may_not_include_${header} PROPERTIES
                       PASS_REGULAR_EXPRESSION "${header_regex}: No such file or directory"
                       LABELS layering TIMEOUT 120
                       # One build tool at a time in the build tree.
                       RESOURCE_LOCK servopneu_build_tree)
endfunction()
