add_executable(e2esim e2esim.cc Analyze.cc Commands.cc)
target_link_libraries(e2esim PRIVATE e2e_engine CLI11::CLI11 fmt::fmt)
