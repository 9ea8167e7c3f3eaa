#include "engine/core/Error.h"

#include <cstdio>

namespace e2e {

namespace {

// The length of the valid UTF-8 sequence at s[i], or 0.
size_t Utf8Length(const std::string& s, size_t i) {
  const auto c = static_cast<unsigned char>(s[i]);
  size_t n = c < 0x80 ? 1 : (c >> 5) == 6 ? 2 : (c >> 4) == 14 ? 3 : (c >> 3) == 30 ? 4 : 0;
  if (n == 0 || i + n > s.size()) return 0;
  for (size_t k = 1; k < n; ++k)
    if ((static_cast<unsigned char>(s[i + k]) >> 6) != 2) return 0;
  return n;
}

// "error" or "warning" at `where`, as the command line words it.
std::string Format(const SourceLocation& where, const char* what, const std::string& message) {
  std::string out;
  if (!where.setting.empty())
    out = "e2esim: " + std::string(what) + ": --" + where.setting +
          ": ";  // the command line's words for it
  else if (where.file.empty())
    out = "e2esim: " + std::string(what) + ": ";
  else
    out =
        where.file + (where.line > 0 ? ":" + std::to_string(where.line) : "") + ": " + what + ": ";
  return out + Printable(message);
}

}  // namespace

std::string Printable(const std::string& text) {
  std::string out;
  for (size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    const size_t n = Utf8Length(text, i);
    if (n == 0 || c < 0x20 || c == 0x7f) {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += c == '\n' ? "\\n" : c == '\t' ? "\\t" : hex;
      ++i;
    } else {
      out.append(text, i, n);
      i += n;
    }
  }
  return out;
}

DiagramError::DiagramError(SourceLocation where, const std::string& message)
    : std::runtime_error(Format(where, "error", message)),
      where_(std::move(where)),
      message_(message) {}

std::string WarningText(const Warning& w) { return Format(w.where, "warning", w.message); }

}  // namespace e2e
