# io: config, packing import, frames (HDF5), run directory (docs/design.md §2 and §3).
# nlohmann-json, HDF5 and OpenSSL stay behind the .cpp files: they are PRIVATE here.

# SHA-256 for frame checksums (libssl-dev). Found here rather than at the top level so
# that only io depends on it; promoted to global so that targets linking the static
# gcm::io elsewhere (tests, apps) can resolve the imported target.
if(NOT TARGET OpenSSL::Crypto)
  find_package(OpenSSL REQUIRED COMPONENTS Crypto)
  set_target_properties(OpenSSL::Crypto PROPERTIES IMPORTED_GLOBAL TRUE)
endif()

gcm_add_module(io
  SOURCES
    src/atomic_file.cpp
    src/checksum.cpp
    src/config_io.cpp
    src/data_read.cpp
    src/dump_read.cpp
    src/frame_io.cpp
    src/hdf5_handle.cpp
    src/json_reader.cpp
    src/packing_check.cpp
    src/packing_read.cpp
    src/packing_rows.cpp
    src/packing_write.cpp
    src/provenance.cpp
    src/run_directory.cpp
    src/run_lock.cpp
    src/run_manifest.cpp
    src/text_fields.cpp
    src/vtk_reconcile.cpp
    src/vtk_writer.cpp
  PUBLIC_DEPS gcm::core
  PRIVATE_DEPS nlohmann_json::nlohmann_json hdf5::hdf5 OpenSSL::Crypto fmt::fmt)
