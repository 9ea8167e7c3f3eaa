target_sources(e2e_engine PRIVATE Filter.cc FilterBank.cc FilterDesign.cc Foton.cc RigidBody.cc Arithmetic.cc Delay.cc FileSource.cc Registry.cc Sources.cc)
