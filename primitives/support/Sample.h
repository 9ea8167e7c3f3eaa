// One block, an instance of a primitive type with its sample parameters:
// the ports `e2esim list`, the catalogue and the editor's palette show.
#pragma once

#include <optional>

#include "engine/core/Catalogue.h"
#include "engine/model/Model.h"

namespace e2e {

// nullopt when the sample cannot be built.
std::optional<Model> SampleInstance(const PrimitiveType& info);

}  // namespace e2e
