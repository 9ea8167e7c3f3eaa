// JSON text for what the engine and the tools write by hand (sweep
// definitions, linearize, modes, run metadata): one string writer, from
// nlohmann-json.
#pragma once

#include <string>

namespace e2e {

// `s` as a JSON string, quoted and escaped (bytes that are not UTF-8
// written as U+FFFD).
std::string JsonString(const std::string& s);

}  // namespace e2e
