# Modules and what each may use (docs/ARCHITECTURE.md says what each owns).
isocut_module(util DEPS Threads::Threads)
isocut_module(volume DEPS isocut_util OpenVDB::openvdb TIFF::TIFF ZLIB::ZLIB TBB::tbb hwy::hwy isocut_nifti isocut_gdcm)
isocut_module(transverse PCH DEPS isocut_volume)
isocut_module(camera DEPS isocut_util glm::glm)
isocut_module(intersect DEPS isocut_util OpenVDB::openvdb hwy::hwy)
# The span test's lanes give the scalar finder's bits only if no a*b + c is
# fused: Highway's AVX2 and AVX-512 targets have FMA.
set_source_files_properties(intersect/linear_lanes.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
isocut_module(traverse PCH DEPS isocut_transverse hwy::hwy)
# The packet sweep's spans are the single-ray DDA's bits only if no a*b + c
# is fused (as the span lanes above); Highway's re-inclusion per target
# wants no precompiled header before it.
set_source_files_properties(traverse/packet_sweep.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off
                            SKIP_PRECOMPILE_HEADERS ON)
isocut_module(scene DEPS isocut_util nlohmann_json::nlohmann_json glm::glm)
isocut_module(render PCH DEPS isocut_traverse isocut_intersect isocut_camera isocut_shade isocut_image isocut_scene isocut_cut isocut_hitbuffer)
isocut_module(shade DEPS isocut_util glm::glm)
isocut_module(image DEPS isocut_util PNG::PNG OpenEXR::OpenEXR)
isocut_module(hitbuffer DEPS isocut_util TBB::tbb)
isocut_module(cut DEPS isocut_hitbuffer isocut_camera isocut_shade glm::glm TBB::tbb hwy::hwy)
# A row's cuts equal a single pixel's to the bit only if no a*b + c is fused
# (cut/cut_view.h): GCC's ISO mode does not fuse, clang's default may within
# an expression wherever the target has FMA, as Highway's AVX2 and AVX-512 do.
target_compile_options(isocut_cut PRIVATE -ffp-contract=off)
isocut_module(bench PCH DEPS isocut_render isocut_distrib isocut_mpi nlohmann_json::nlohmann_json embree)
isocut_module(measure DEPS isocut_camera isocut_image isocut_scene)
isocut_module(viewer DEPS isocut_render isocut_cut isocut_measure)
# Bricks of a volume and the merge of their hit buffers: MPI-free (mpi/ moves the bytes).
isocut_module(distrib DEPS isocut_render)
isocut_module(mpi DEPS isocut_distrib MPI::MPI_CXX)
