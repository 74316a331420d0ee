#   isocut_app(NAME DIR [PCH] <libraries...>)   PCH: as for isocut_module
function(isocut_app name dir)
  cmake_parse_arguments(A "PCH" "" "" ${ARGN})
  file(GLOB _src CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_executable(${name} ${_src})
  target_link_libraries(${name} PRIVATE ${A_UNPARSED_ARGUMENTS} CLI11::CLI11)
  target_compile_options(${name} PRIVATE -Wall -Wextra)
  target_compile_definitions(${name} PRIVATE ISOCUT_VERSION="${PROJECT_VERSION}")
  if(A_PCH)
    isocut_pch(${name})
  endif()
endfunction()

isocut_app(isocut-convert convert PCH isocut_transverse)
isocut_app(isocut-render render PCH isocut_render isocut_measure isocut_mpi)
isocut_app(isocut-bench bench isocut_bench)

# The viewer: GLFW + OpenGL 3.3 core + Debian's Dear ImGui (libimgui-dev ships
# libimgui.a with the GLFW and OpenGL3 backends compiled in; its font code
# links Debian's separate stb library).
if(ISOCUT_BUILD_VIEWER)
  find_path(ISOCUT_IMGUI_INCLUDE imgui.h PATH_SUFFIXES imgui REQUIRED)
  find_library(ISOCUT_IMGUI_LIB imgui REQUIRED)
  find_library(ISOCUT_STB_LIB stb REQUIRED)
  add_library(isocut_imgui INTERFACE)
  target_include_directories(isocut_imgui INTERFACE ${ISOCUT_IMGUI_INCLUDE})
  target_link_libraries(isocut_imgui INTERFACE ${ISOCUT_IMGUI_LIB} ${ISOCUT_STB_LIB} ${CMAKE_DL_LIBS})
  isocut_app(isocut-view view isocut_viewer glfw OpenGL::GL isocut_imgui)
  target_compile_definitions(isocut-view PRIVATE GL_GLEXT_PROTOTYPES)
endif()
