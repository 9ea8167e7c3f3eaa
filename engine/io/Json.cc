#include "engine/io/Json.h"

#include <nlohmann/json.hpp>

namespace e2e {

std::string JsonString(const std::string& s) {
  return nlohmann::json(s).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace e2e
