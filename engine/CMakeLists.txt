# The engine: diagram → model → schedule → plan → run, and the analyses. It
# knows no primitive; primitives/ is a library on top of it.
file(GLOB E2E_ENGINE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*/*.cc)
add_library(e2e_engine STATIC ${E2E_ENGINE_SOURCES})
target_include_directories(e2e_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(e2e_engine PRIVATE E2ESIM_BOX_DIR="${PROJECT_SOURCE_DIR}/boxes"
  E2ESIM_VERSION="${PROJECT_VERSION}")
find_package(Threads REQUIRED)
target_link_libraries(e2e_engine PUBLIC Eigen3::Eigen fmt::fmt Threads::Threads PRIVATE pugixml::pugixml nlohmann_json::nlohmann_json
  muparser::muparser Boost::graph PkgConfig::FFTW3 PkgConfig::HDF5 PkgConfig::LIBDEFLATE PkgConfig::LZ4)
