// The page's files, built from tools/web by esbuild and linked into e2esim.
#pragma once

#include <string_view>

namespace e2e {

struct Asset {
  std::string_view content;
  const char* mime;
};

// "index.html", "app.js", "app.css"; nullptr for another name.
const Asset* FindAsset(std::string_view name);

}  // namespace e2e
