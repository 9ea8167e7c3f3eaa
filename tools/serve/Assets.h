// The page's files, built from tools/web by esbuild and linked into e2esim.
#pragma once

#include <string>
#include <string_view>

namespace e2e {

struct Asset {
  std::string_view content;
  const char* mime;
  // Made once, at the first look-up: the content deflated for gzip
  // (libdeflate at its best level: the 1.6 MB script to 0.4 MB, where
  // compressing it again for each request took seconds), and a hash of
  // the content that names this build of it (16 hexadecimal digits).
  std::string gzip;
  std::string hash;
};

// "index.html", "app.js", "app.css"; nullptr for another name.
const Asset* FindAsset(std::string_view name);

}  // namespace e2e
