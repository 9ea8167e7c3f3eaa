add_library(e2e_engine STATIC
  Block.cc Csv.cc Error.cc Loader.cc Model.cc Params.cc Scheduler.cc Scope.cc Simulator.cc
  Fuse.cc Linearize.cc Measure.cc Spectrum.cc)
target_include_directories(e2e_engine PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(e2e_engine PRIVATE E2ESIM_BOX_DIR="${PROJECT_SOURCE_DIR}/boxes")
target_link_libraries(e2e_engine PUBLIC Eigen3::Eigen fmt::fmt PRIVATE pugixml::pugixml
  muparser::muparser Boost::graph PkgConfig::FFTW3)
