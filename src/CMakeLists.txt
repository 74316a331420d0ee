# Modules and what each may use (docs/ARCHITECTURE.md says what each owns).
isocut_module(util DEPS Threads::Threads)
isocut_module(volume DEPS isocut_util OpenVDB::openvdb OpenImageIO::OpenImageIO ZLIB::ZLIB TBB::tbb)
isocut_module(transverse DEPS isocut_volume)
isocut_module(camera DEPS isocut_util glm::glm)
isocut_module(intersect DEPS isocut_util OpenVDB::openvdb)
isocut_module(traverse DEPS isocut_transverse)
isocut_module(scene DEPS isocut_util nlohmann_json::nlohmann_json glm::glm)
