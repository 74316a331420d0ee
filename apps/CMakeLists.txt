function(isocut_app name dir)
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_executable(${name} ${_src})
  target_link_libraries(${name} PRIVATE ${ARGN} CLI11::CLI11)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE ISOCUT_VERSION="${PROJECT_VERSION}")
endfunction()

isocut_app(isocut-convert convert isocut_transverse)
