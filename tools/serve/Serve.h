// e2esim serve: the diagram editor in a browser (docs/web.md).
#pragma once

#include <string>

namespace e2e {

struct ServeArgs {
  std::string diagram;  // opened first; empty: the page lists the folder's diagrams
  int port = 0;         // 0: a free one
};

// Serves the folder it is started in until SIGINT or SIGTERM; prints the
// address with its token. Returns the exit status.
int ServeCommand(const ServeArgs& args);

}  // namespace e2e
