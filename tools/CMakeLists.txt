# The e2esim command line: main.cc parses, one file per subcommand runs it
# (the library e2e_cli, which e2esim-mpi shares).
file(GLOB E2E_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
list(REMOVE_ITEM E2E_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
add_library(e2e_cli STATIC ${E2E_CLI_SOURCES})
target_link_libraries(e2e_cli PUBLIC e2e_primitives CLI11::CLI11 fmt::fmt)
target_compile_definitions(e2e_cli PRIVATE E2ESIM_VERSION="${PROJECT_VERSION}")
add_executable(e2esim cli/main.cc)
target_link_libraries(e2esim PRIVATE e2e_cli)
target_compile_definitions(e2esim PRIVATE E2ESIM_VERSION="${PROJECT_VERSION}")

# e2esim-mpi: `sweep` across the ranks of an MPI job (docs/sweeps.md).
find_package(MPI COMPONENTS CXX)
if(MPI_CXX_FOUND)
  add_executable(e2esim-mpi mpi/main.cc)
  target_link_libraries(e2esim-mpi PRIVATE e2e_cli MPI::MPI_CXX)
  target_compile_definitions(e2esim-mpi PRIVATE E2ESIM_VERSION="${PROJECT_VERSION}")
  set(E2ESIM_MPI_BUILT ON PARENT_SCOPE)
else()
  message(STATUS "Open MPI not found (libopenmpi-dev): e2esim-mpi is not built")
endif()
