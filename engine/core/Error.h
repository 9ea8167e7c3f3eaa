// Errors that reach the user. A DiagramError carries the place in a file it is
// about and prints compiler-style ("file:line: error: message"), so editors can
// jump to it; the command line turns it into exit status 2. A RunError is a
// failure while running (exit status 1). A ParamError is thrown by a primitive
// about one of its parameters; the loader adds the file and line.
#pragma once

#include <stdexcept>
#include <string>

namespace e2e {

struct SourceLocation {
  SourceLocation() = default;
  SourceLocation(std::string f, int l, std::string s = "")
      : file(std::move(f)), line(l), setting(std::move(s)) {}
  std::string file;
  int line = 0;
  // A setting of the run rather than a place in a file: "set NAME", "rate",
  // "duration", "event TEXT", "seeds", "reduce", … — the engine's name of
  // it, which each front end words in its own terms (the command line as
  // the option --set NAME, Python as the argument set['NAME']).
  std::string setting;
};

// A warning about something the user may not have meant: where, and what.
// Each front end words it (the command line as WarningText, the editor's
// page at the block, Python with its own names of the settings).
struct Warning {
  SourceLocation where;
  std::string message;
};
// As the command line prints it: "FILE:LINE: warning: …", "e2esim: warning:
// --set NAME: …" for a setting of the run, "e2esim: warning: …" for none.
std::string WarningText(const Warning& w);

// Where a mistake in a setting of the run is reported.
inline SourceLocation AtSetting(std::string setting) { return {"", 0, std::move(setting)}; }

// `text` with control characters and bytes that are not UTF-8 written as
// \xNN, so that a message never echoes raw bytes of a binary file.
std::string Printable(const std::string& text);

class DiagramError : public std::runtime_error {
 public:
  DiagramError(SourceLocation where, const std::string& message);
  const SourceLocation& where() const { return where_; }
  const std::string& message() const { return message_; }

 private:
  SourceLocation where_;
  std::string message_;
};

class RunError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ParamError : public std::runtime_error {
 public:
  ParamError(std::string param, const std::string& message)
      : std::runtime_error(message), param_(std::move(param)) {}
  const std::string& param() const { return param_; }

 private:
  std::string param_;
};

}  // namespace e2e
