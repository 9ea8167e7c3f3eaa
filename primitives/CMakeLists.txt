# The primitives: their own library, which depends on the engine. Every
# source of this folder is a primitive (one file, or a pair with its
# header), the registry, or support code under support/.
file(GLOB E2E_PRIMITIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(e2e_primitives STATIC ${E2E_PRIMITIVE_SOURCES})
target_link_libraries(e2e_primitives PUBLIC e2e_engine PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
