#include "tools/serve/Assets.h"

#include <fmt/format.h>
#include <libdeflate.h>

#include <cstdint>
#include <cstring>
#include <memory>

// Each file's bytes, by the assembler's .incbin (CMake makes this object
// depend on the files). E2ESIM_WEB_DIR is the folder esbuild wrote.
#define E2E_ASSET(sym, file)                                                                \
  __asm__(".section .rodata\n.balign 16\n.global " #sym "\n.hidden " #sym "\n" #sym         \
          ":\n.incbin \"" E2ESIM_WEB_DIR "/" file "\"\n.global " #sym "_end\n.hidden " #sym \
          "_end\n" #sym "_end:\n.byte 0\n.previous\n");                                     \
  extern "C" const char sym[], sym##_end[];

E2E_ASSET(e2e_web_index_html, "index.html")
E2E_ASSET(e2e_web_app_js, "app.js")
E2E_ASSET(e2e_web_app_css, "app.css")

namespace e2e {

namespace {

Asset Made(std::string_view content, const char* mime) {
  Asset a{content, mime, {}, {}};
  std::unique_ptr<libdeflate_compressor, void (*)(libdeflate_compressor*)> z(
      libdeflate_alloc_compressor(12), libdeflate_free_compressor);
  if (z) {
    a.gzip.resize(libdeflate_gzip_compress_bound(z.get(), content.size()));
    a.gzip.resize(libdeflate_gzip_compress(z.get(), content.data(), content.size(), a.gzip.data(),
                                           a.gzip.size()));
  }
  std::uint64_t h = 0xcbf29ce484222325ull;  // FNV-1a
  for (const char ch : content) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001b3ull;
  a.hash = fmt::format("{:016x}", h);
  return a;
}

}  // namespace

const Asset* FindAsset(std::string_view name) {
  static const Asset index =
      Made({e2e_web_index_html, std::size_t(e2e_web_index_html_end - e2e_web_index_html)},
           "text/html; charset=utf-8");
  static const Asset js = Made({e2e_web_app_js, std::size_t(e2e_web_app_js_end - e2e_web_app_js)},
                               "text/javascript; charset=utf-8");
  static const Asset css =
      Made({e2e_web_app_css, std::size_t(e2e_web_app_css_end - e2e_web_app_css)},
           "text/css; charset=utf-8");
  if (name == "index.html") return &index;
  if (name == "app.js") return &js;
  if (name == "app.css") return &css;
  return nullptr;
}

}  // namespace e2e
