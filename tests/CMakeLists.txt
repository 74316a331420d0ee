include(GoogleTest)

# Where the real datasets live; tests that need them fail under CI when absent
# and skip with a message elsewhere.
set(ISOCUT_SHARED_VOLUMES "${PROJECT_SOURCE_DIR}/../shared/volumes" CACHE PATH
    "Directory holding CThead/, MRbrain/, ... (see README)")

add_library(isocut_testing STATIC support/test_support.cpp)
target_include_directories(isocut_testing PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(isocut_testing PUBLIC GTest::gtest)
# Paths reach the tests as compile-time defaults (support/test_paths.h.in).
configure_file(support/test_paths.h.in support/test_paths.h @ONLY)
target_include_directories(isocut_testing PRIVATE ${CMAKE_CURRENT_BINARY_DIR})

# One executable per src/ module (tests mirror src/).
isocut_test(util DEPS isocut_util)
isocut_test(volume DEPS isocut_volume)
isocut_test(transverse PCH DEPS isocut_transverse)
isocut_test(camera DEPS isocut_camera)
isocut_test(intersect DEPS isocut_intersect)
isocut_test(traverse DEPS isocut_traverse isocut_camera)
isocut_test(scene DEPS isocut_scene)
isocut_test(shade DEPS isocut_shade)
isocut_test(image DEPS isocut_image)

# The apps end to end (they run the built executables).
isocut_test(apps DEPS isocut_transverse isocut_image)
if(TARGET test_apps)
  add_dependencies(test_apps isocut-convert)
  add_dependencies(test_apps isocut-render)
endif()
isocut_test(render PCH DEPS isocut_render)
isocut_test(hitbuffer DEPS isocut_hitbuffer)
isocut_test(cut DEPS isocut_cut)
# Its scalar references must round as the cut module does (src/CMakeLists.txt).
target_compile_options(test_cut PRIVATE -ffp-contract=off)
isocut_test(robustness DEPS isocut_render isocut_cut isocut_hitbuffer isocut_scene)
isocut_test(measure DEPS isocut_measure)
isocut_test(viewer DEPS isocut_viewer)
isocut_test(distrib PCH DEPS isocut_distrib)

# The viewer's scripted session under Xvfb (tests/view), when the viewer is built.
if(TARGET isocut-view)
  # One Xvfb at a time: `xvfb-run -a` servers started together can race for a display.
  isocut_test(view DEPS isocut_image LOCK xvfb)
  add_dependencies(test_view isocut-view isocut-render isocut-convert)
endif()
isocut_test(bench PCH DEPS isocut_bench)
if(TARGET test_bench AND TARGET isocut-bench)
  add_dependencies(test_bench isocut-bench)  # the distributed suite under mpirun
endif()
