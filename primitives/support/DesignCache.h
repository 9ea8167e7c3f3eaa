// Designs that take long to compute (a SeismicNoise's shaping filter: up to
// a second of fitting) kept between runs, in the user's cache folder.
//
// Where: $E2ESIM_CACHE if set ("off": no cache), else
// $XDG_CACHE_HOME/e2esim, else $HOME/.cache/e2esim. Each design is one text
// file named by a hash of its key; the file holds the whole key and the
// numbers in %.17g and ends in a checksum of all before it, so what is read
// back is the design to the bit; a file of another key, a partial, a damaged
// one (its checksum) or an unstable design is ignored, and the design
// computed again and written in its place. Only a regular file is read (a
// FIFO or a device where an entry should be is never opened to wait on). Writes go to a temporary
// file renamed into place, so runs in parallel never read half a file. A folder that cannot be
// written is no error: the design is computed each time, as without a cache.
#pragma once

#include <optional>
#include <string>

#include "primitives/support/NoiseShaping.h"

namespace e2e {

std::optional<ShapingFilter> CachedShapingFilter(const std::string& key);
void CacheShapingFilter(const std::string& key, const ShapingFilter& filter);

}  // namespace e2e
