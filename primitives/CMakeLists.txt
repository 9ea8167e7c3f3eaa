target_sources(e2e_engine PRIVATE Arithmetic.cc Delay.cc FileSource.cc Registry.cc Sources.cc)
