add_executable(engine_bench engine_bench.cc)
target_link_libraries(engine_bench PRIVATE e2e_engine benchmark::benchmark)
add_executable(filter_bench filter_bench.cc)
target_link_libraries(filter_bench PRIVATE e2e_engine benchmark::benchmark)
