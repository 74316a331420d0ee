# One static library per src/ module, so a module's tests build and link only
# what that module needs (OpenVDB translation units are expensive on 2 cores).
#   isocut_module(NAME [PCH] DEPS <targets...>)
# PCH: most of the module's files include OpenVDB's grid headers, so they are
# precompiled once for it (cmake/BuildSpeed.cmake). Not for modules where few
# do: including them through the PCH still costs each file ~2.7 s of code
# generation, more than a light file takes in all.
function(isocut_module name)
  cmake_parse_arguments(M "PCH" "" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  file(GLOB _hdr CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.h)
  if(_src)
    add_library(isocut_${name} STATIC ${_src} ${_hdr})
    target_include_directories(isocut_${name} PUBLIC ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(isocut_${name} PUBLIC ${M_DEPS})
    target_compile_options(isocut_${name} PRIVATE -Wall -Wextra)
    if(M_PCH)
      isocut_pch(isocut_${name})
    endif()
  else()
    add_library(isocut_${name} INTERFACE)
    target_include_directories(isocut_${name} INTERFACE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(isocut_${name} INTERFACE ${M_DEPS})
  endif()
  add_library(isocut::${name} ALIAS isocut_${name})
endfunction()

# tests/<module>/*.cpp → one GoogleTest executable test_<module>.
#   isocut_test(NAME [PCH] DEPS <targets...> [LOCK <resource>])
# LOCK: tests that share the resource never run at once under ctest -j.
# PCH: as for isocut_module.
function(isocut_test name)
  cmake_parse_arguments(T "PCH" "LOCK" "DEPS" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT _src)
    return()
  endif()
  add_executable(test_${name} ${_src})
  target_link_libraries(test_${name} PRIVATE ${T_DEPS} isocut_testing GTest::gtest_main)
  target_compile_options(test_${name} PRIVATE -Wall -Wextra)
  if(T_PCH)
    isocut_pch(test_${name})
  endif()
  # Paths reach the tests as compile-time defaults of isocut_testing (a list in
  # gtest_discover_tests' ENVIRONMENT property keeps only its first entry).
  # TIMEOUT: a test that hangs (a collective one MPI rank never reaches, a
  # wait on a thread) fails after 10 minutes instead of holding the CI run to
  # its limit; the slowest test takes about 15 s in Release.
  if(T_LOCK)
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600 RESOURCE_LOCK ${T_LOCK})
  else()
    gtest_discover_tests(test_${name} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 600)
  endif()
endfunction()
