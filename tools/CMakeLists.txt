# The e2esim command line: main.cc parses, one file per subcommand runs it.
file(GLOB E2E_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
add_executable(e2esim ${E2E_CLI_SOURCES})
target_link_libraries(e2esim PRIVATE e2e_primitives CLI11::CLI11 fmt::fmt)
target_compile_definitions(e2esim PRIVATE E2ESIM_VERSION="${PROJECT_VERSION}")
