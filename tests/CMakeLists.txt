file(GLOB_RECURSE E2E_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*Test.cc)
add_executable(e2esim_tests Harness.cc ${E2E_TEST_SOURCES})
find_package(Threads REQUIRED)
target_link_libraries(e2esim_tests PRIVATE e2e_primitives e2e_serve GTest::gtest_main Threads::Threads)
target_compile_definitions(e2esim_tests PRIVATE
  E2ESIM_EXE="$<TARGET_FILE:e2esim>"
  E2ESIM_EXAMPLES="${PROJECT_SOURCE_DIR}/examples"
  E2ESIM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(e2esim_tests e2esim)
include(GoogleTest)
gtest_discover_tests(e2esim_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
target_sources(e2esim_tests PRIVATE fuzz/Targets.cc)

# The Python module's tests (pytest from Debian, against Debian's python3).
if(E2ESIM_PYTHON_BUILT)
  # The long files (a grid of exact holds against mpmath; the PRFPMI's
  # loops twice; the DRFPMI locked for 60 s; runs measured against tf) run as tests of
  # their own, beside the rest.
  set(E2E_PY_ENV
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;E2ESIM_EXE=$<TARGET_FILE:e2esim>;E2ESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
  set(E2E_PY_LONG test_exact_hold.py test_prfpmi_boxes.py test_drfpmi_lock.py test_substeps.py)
  set(E2E_PY_IGNORE "")
  foreach(f ${E2E_PY_LONG})
    list(APPEND E2E_PY_IGNORE --ignore=${CMAKE_CURRENT_SOURCE_DIR}/python/${f})
    string(REGEX REPLACE "^test_(.*)\\.py$" "\\1" name ${f})
    add_test(NAME Python.${name}
      COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python/${f})
    set_tests_properties(Python.${name} PROPERTIES TIMEOUT 900 ENVIRONMENT "${E2E_PY_ENV}")
  endforeach()
  add_test(NAME Python.pytest
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${E2E_PY_IGNORE}
            ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.pytest PROPERTIES TIMEOUT 600 ENVIRONMENT "${E2E_PY_ENV}")
endif()

# e2esim-mpi on two ranks against the threaded sweep (needs Open MPI's mpirun).
if(E2ESIM_MPI_BUILT AND E2ESIM_PYTHON_BUILT)
  add_test(NAME Mpi.sweep
    COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/mpi)
  set_tests_properties(Mpi.sweep PROPERTIES TIMEOUT 600 ENVIRONMENT
    "E2ESIM_EXE=$<TARGET_FILE:e2esim>;E2ESIM_MPI_EXE=$<TARGET_FILE:e2esim-mpi>;E2ESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()

# e2esim serve (docs/web.md): what it refuses (pytest), and the page in a real
# browser (Debian's chromium, driven by puppeteer-core from tools/web).
add_test(NAME Web.security
  COMMAND /usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/web)
set_tests_properties(Web.security PROPERTIES TIMEOUT 300 ENVIRONMENT
  "E2ESIM_EXE=$<TARGET_FILE:e2esim>;E2ESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
find_program(E2ESIM_NODE node REQUIRED)
add_test(NAME Web.browser COMMAND ${E2ESIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/editor.mjs)
set_tests_properties(Web.browser PROPERTIES TIMEOUT 300 ENVIRONMENT
  "E2ESIM_EXE=$<TARGET_FILE:e2esim>;E2ESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};E2ESIM_WEB_MODULES=${E2ESIM_WEB_MODULES};E2ESIM_SHOTS=${PROJECT_BINARY_DIR}/web-shots")
add_test(NAME Web.other_page COMMAND ${E2ESIM_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/web/other_page.mjs)
set_tests_properties(Web.other_page PROPERTIES TIMEOUT 300 ENVIRONMENT
  "E2ESIM_EXE=$<TARGET_FILE:e2esim>;E2ESIM_SOURCE_DIR=${PROJECT_SOURCE_DIR};E2ESIM_WEB_MODULES=${E2ESIM_WEB_MODULES}")
