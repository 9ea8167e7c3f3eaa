# The primitives: their own library, which depends on the engine. Every
# source of this folder is a primitive (one file, or a pair with its
# header), the registry, or support code under support/.
file(GLOB E2E_PRIMITIVE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/support/*.cc)
add_library(e2e_primitives STATIC ${E2E_PRIMITIVE_SOURCES})
target_link_libraries(e2e_primitives PUBLIC e2e_engine PRIVATE fmt::fmt nlohmann_json::nlohmann_json)
# glibc's vector math (libmvec, in libc6-dev): the fast batches' Gaussian
# samples, four lanes at once (primitives/WhiteNoise.cc); without it they
# are drawn one lane at a time.
find_library(E2ESIM_LIBMVEC mvec)
if(E2ESIM_LIBMVEC AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  target_link_libraries(e2e_primitives PUBLIC ${E2ESIM_LIBMVEC})
  target_compile_definitions(e2e_primitives PRIVATE E2ESIM_HAVE_LIBMVEC)
endif()
