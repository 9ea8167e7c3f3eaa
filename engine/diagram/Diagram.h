// A diagram as written: the elements of the XML files, with where each was
// written. The loader fills it; Model flattens it into primitives.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "engine/core/Error.h"
#include "engine/core/Params.h"  // ParamRange: a box parameter's range="…"

namespace e2e {

struct ParamDef {
  std::string name;
  std::string value;
  SourceLocation where;
  std::optional<ParamRange> range;  // <param … range="…">; checked where the box is used
};

struct BlockDef {
  std::string name;
  std::string type;
  std::vector<ParamDef> params;
  SourceLocation where;
  std::string dir;   // folder of the declaring file, for file parameters
  std::string rate;  // rate="…" (Hz, an expression): the block's or the instance's; "" inherits
};

struct ConnectDef {
  std::string from;
  std::string to;
  SourceLocation where;
};

struct ProbeDef {
  std::string name;
  std::string signal;
  std::string every = "1";
  SourceLocation where;
  std::string decimate;  // decimate="N": filtered, then every N steps (Model.h, Probe)
};

// <event time="T" set="NAME=VALUE"/>: a parameter changed during a run.
struct EventDef {
  std::string time, set;
  SourceLocation where;
};

struct PortDef {
  std::string name;
  SourceLocation where;
};

struct BoxDef {
  std::string name;
  SourceLocation where;
  std::string dir;
  std::vector<ParamDef> params;
  std::vector<PortDef> inputs;
  std::vector<PortDef> outputs;
  // Optical ports (<optical name="front"/>): light passes through them to a
  // component's optical port inside, both ways (docs/optics.md, "Light
  // across box boundaries").
  std::vector<PortDef> opticals;
  std::vector<BlockDef> blocks;
  std::vector<ConnectDef> connects;
  std::vector<ProbeDef> probes;
};

struct Diagram {
  BoxDef top;  // the <diagram> element: its params are the diagram's
  std::string rate = "16384";
  std::string dt;  // set instead of rate when given
  std::string duration;
  SourceLocation rate_where;
  SourceLocation duration_where;
  // How nonlinear continuous groups are integrated (engine/model/Continuous.h).
  std::string integrator;  // "rk4" (the default when empty)
  std::string substeps;    // an expression; "1" when empty
  std::map<std::string, std::shared_ptr<BoxDef>> boxes;
  std::vector<EventDef> events;
  // FNV-1a over the text of every file read (the diagram, then its
  // libraries, in reading order): another value means an edited diagram.
  std::uint64_t digest = 0xcbf29ce484222325ull;
};

// Reads a diagram file and every library it includes (relative to the
// including file, then the box path: the project's boxes/ and the folders of
// E2ESIM_BOX_PATH). Throws DiagramError.
Diagram LoadDiagram(const std::string& path);
// The same, with the files whose canonical paths `unsaved` holds read from
// its texts instead (an editor's changes not yet saved: e2esim serve).
Diagram LoadDiagram(const std::string& path, const std::map<std::string, std::string>& unsaved);
// The same for the text of a diagram file at `path` (which need not exist;
// its folder is where includes are looked for first).
Diagram LoadDiagramText(const std::string& text, const std::string& path);

// The folders searched for included libraries after the including file's own.
std::vector<std::string> BoxPath();

// The file of the box library (a directory of BoxPath) that declares a box
// named `name`, as an <include file="…"/> would name it, or "" if none does:
// for the message when a diagram names a box it does not include.
std::string LibraryFileOfBox(const std::string& name);

}  // namespace e2e
