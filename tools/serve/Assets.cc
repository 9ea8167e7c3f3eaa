#include "tools/serve/Assets.h"

#include <cstring>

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

const Asset* FindAsset(std::string_view name) {
  static const Asset index{
      {e2e_web_index_html, std::size_t(e2e_web_index_html_end - e2e_web_index_html)},
      "text/html; charset=utf-8"};
  static const Asset js{{e2e_web_app_js, std::size_t(e2e_web_app_js_end - e2e_web_app_js)},
                        "text/javascript; charset=utf-8"};
  static const Asset css{{e2e_web_app_css, std::size_t(e2e_web_app_css_end - e2e_web_app_css)},
                         "text/css; charset=utf-8"};
  if (name == "index.html") return &index;
  if (name == "app.js") return &js;
  if (name == "app.css") return &css;
  return nullptr;
}

}  // namespace e2e
