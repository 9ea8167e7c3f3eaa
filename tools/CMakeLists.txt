# The e2esim command line: main.cc parses, one file per subcommand runs it
# (the library e2e_cli, which e2esim-mpi shares).
file(GLOB E2E_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
list(REMOVE_ITEM E2E_CLI_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
add_library(e2e_cli STATIC ${E2E_CLI_SOURCES})
target_link_libraries(e2e_cli PUBLIC e2e_primitives CLI11::CLI11 fmt::fmt)
target_compile_definitions(e2e_cli PRIVATE E2ESIM_VERSION="${PROJECT_VERSION}")
add_executable(e2esim cli/main.cc)
target_link_libraries(e2esim PRIVATE e2e_cli e2e_serve)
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

# e2esim serve (docs/web.md): the server in C++ (cpp-httplib from Debian);
# the page from tools/web, its npm packages pinned in package-lock.json,
# installed and bundled by esbuild at build time into build/web, and linked
# into the executable (serve/Assets.cc).
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
find_program(E2ESIM_NPM npm REQUIRED)
set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_out ${PROJECT_BINARY_DIR}/web)
file(MAKE_DIRECTORY ${web_out})
add_custom_command(
  OUTPUT ${web_out}/node_modules/.package-lock.json
  COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/package.json ${web_src}/package-lock.json ${web_out}
  COMMAND ${E2ESIM_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  WORKING_DIRECTORY ${web_out}
  DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
  COMMENT "npm ci: the page's packages (tools/web/package-lock.json)")
file(GLOB web_sources CONFIGURE_DEPENDS ${web_src}/src/*)
add_custom_command(
  OUTPUT ${web_out}/app.js ${web_out}/app.css ${web_out}/index.html
  COMMAND ${CMAKE_COMMAND} -E env NODE_PATH=${web_out}/node_modules
          ${web_out}/node_modules/.bin/esbuild ${web_src}/src/app.js --bundle --minify
          --format=esm --target=es2020 --outdir=${web_out} --log-level=warning
  COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/src/index.html ${web_out}/index.html
  DEPENDS ${web_sources} ${web_out}/node_modules/.package-lock.json
  COMMENT "esbuild: the page of e2esim serve")
add_custom_target(e2e_web DEPENDS ${web_out}/app.js ${web_out}/app.css ${web_out}/index.html)
file(GLOB E2E_SERVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/serve/*.cc)
add_library(e2e_serve STATIC ${E2E_SERVE_SOURCES})
target_link_libraries(e2e_serve PUBLIC e2e_cli PkgConfig::HTTPLIB nlohmann_json::nlohmann_json
                                       pugixml::pugixml fmt::fmt PkgConfig::LIBDEFLATE)
target_compile_definitions(e2e_serve PRIVATE E2ESIM_WEB_DIR="${web_out}")
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/serve/Assets.cc PROPERTIES OBJECT_DEPENDS
  "${web_out}/app.js;${web_out}/app.css;${web_out}/index.html")
add_dependencies(e2e_serve e2e_web)
set(E2ESIM_WEB_MODULES ${web_out}/node_modules PARENT_SCOPE)
