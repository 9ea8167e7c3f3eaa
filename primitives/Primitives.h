// Factories of the primitive types, one per type; the table that names them
// is primitives/Registry.cc.
#pragma once

#include <memory>

#include "engine/Block.h"
#include "engine/Params.h"

namespace e2e {

#define E2E_FACTORY(Name) std::unique_ptr<Block> Make##Name(const Params&, const BuildContext&)
E2E_FACTORY(Constant);
E2E_FACTORY(Delay);
E2E_FACTORY(FileSource);
E2E_FACTORY(Filter);
E2E_FACTORY(FilterBank);
E2E_FACTORY(Gain);
E2E_FACTORY(Matrix);
E2E_FACTORY(Product);
E2E_FACTORY(RigidBody);
E2E_FACTORY(SeismicNoise);
E2E_FACTORY(Sine);
E2E_FACTORY(Step);
E2E_FACTORY(Sum);
E2E_FACTORY(WhiteNoise);
#undef E2E_FACTORY

}  // namespace e2e
