// The standard primitive catalogue: every primitive type of this folder.
#pragma once

#include "engine/core/Catalogue.h"

namespace e2e {

const Catalogue& StandardPrimitives();

}  // namespace e2e
