# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).

# TBB first, so OpenVDB's find module reuses the official TBB::tbb target.
find_package(TBB CONFIG REQUIRED)

# Debian ships OpenVDB with a find module only.
list(APPEND CMAKE_MODULE_PATH /usr/lib/x86_64-linux-gnu/cmake/OpenVDB)
find_package(OpenVDB REQUIRED COMPONENTS openvdb)

# Image files through the format libraries themselves (image/, volume/): not
# OpenImageIO, whose Debian build pulls in 261 shared libraries and costs every
# process 0.4-0.5 s of relocation at start-up (BENCHMARKS.md).
find_package(PNG REQUIRED)
find_package(TIFF REQUIRED)
find_package(OpenEXR CONFIG REQUIRED)

find_package(ZLIB REQUIRED)

# niftilib (libnifti2-dev). Debian 12's NIFTIConfig.cmake names /usr/lib/libznz.so.3.0.0
# and /usr/lib/libnifti2.so.2.1.0, without the multiarch directory the files are in,
# so the headers and libraries are found directly.
find_path(NIFTI_INCLUDE_DIR nifti2_io.h PATH_SUFFIXES nifti REQUIRED)
find_library(NIFTI2_LIBRARY nifti2 REQUIRED)
find_library(ZNZ_LIBRARY znz REQUIRED)
add_library(isocut_nifti INTERFACE IMPORTED)
target_include_directories(isocut_nifti SYSTEM INTERFACE ${NIFTI_INCLUDE_DIR})
target_link_libraries(isocut_nifti INTERFACE ${NIFTI2_LIBRARY} ${ZNZ_LIBRARY} ZLIB::ZLIB m)
# GDCM (libgdcm-dev). Its GDCMConfig.cmake works for the libraries but warns
# about every tool of libgdcm-tools that is not installed, so the headers and
# the libraries isocut uses are found directly.
find_path(GDCM_INCLUDE_DIR gdcmImageReader.h PATH_SUFFIXES gdcm-3.0 REQUIRED)
find_library(GDCM_MSFF_LIBRARY gdcmMSFF REQUIRED)
find_library(GDCM_DSED_LIBRARY gdcmDSED REQUIRED)
find_library(GDCM_COMMON_LIBRARY gdcmCommon REQUIRED)
find_library(GDCM_DICT_LIBRARY gdcmDICT REQUIRED)
add_library(isocut_gdcm INTERFACE IMPORTED)
target_include_directories(isocut_gdcm SYSTEM INTERFACE ${GDCM_INCLUDE_DIR})
target_link_libraries(isocut_gdcm INTERFACE ${GDCM_MSFF_LIBRARY} ${GDCM_DICT_LIBRARY} ${GDCM_DSED_LIBRARY}
                                            ${GDCM_COMMON_LIBRARY})

# Embree 3 (libembree-dev): the mesh route isocut-bench measures isocut against.
# Its config looks TBB up again, which finds the target made above.
find_package(embree 3 CONFIG REQUIRED)

# Highway (libhwy-dev): SIMD kernels compiled for several targets and chosen at
# run time, so the build stays baseline x86-64 (cut/row_kernels.h).
find_package(hwy CONFIG REQUIRED)

# Open MPI (libopenmpi-dev): the cast over bricks (src/mpi, mpirun -np N isocut-render).
find_package(MPI REQUIRED COMPONENTS CXX)

find_package(glm CONFIG REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json CONFIG REQUIRED)
find_package(Threads REQUIRED)

if(ISOCUT_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
endif()
if(ISOCUT_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
endif()
if(ISOCUT_BUILD_VIEWER)
  find_package(glfw3 CONFIG REQUIRED)
  set(OpenGL_GL_PREFERENCE GLVND)
  find_package(OpenGL REQUIRED)
endif()
