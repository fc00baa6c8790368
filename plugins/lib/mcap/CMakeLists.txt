# MCAP files (the format of ROS 2 bags and Foxglove), written and read after the public specification: chunked,
# zstd / lz4 compressed (Debian's libzstd and liblz4), with a summary and per-channel statistics; recovery of a
# file cut off mid-run.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PUSHFLOW_ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(PUSHFLOW_LZ4 REQUIRED IMPORTED_TARGET liblz4)
find_package(ZLIB REQUIRED)
add_library(pushflow_mcap STATIC writer.cpp reader.cpp compression.cpp)
add_library(pushflow::mcap ALIAS pushflow_mcap)
target_include_directories(pushflow_mcap PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(pushflow_mcap PUBLIC pushflow::sdk PRIVATE PkgConfig::PUSHFLOW_ZSTD PkgConfig::PUSHFLOW_LZ4
  ZLIB::ZLIB pushflow_warnings)

pushflow_add_test(NAME mcap_test SOURCES mcap_test.cpp LIBS pushflow_mcap)
