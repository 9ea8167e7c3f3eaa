// The subcommands of the e2esim executable. Each returns the exit status:
// 0 success, 2 bad diagram or command line, 1 a failure while running.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace e2e {

struct RunArgs {
  std::string diagram;
  std::string output;  // empty: stdout
  std::optional<double> duration, rate;
  std::vector<std::string> sets;
  std::uint64_t seed = 0;
  bool quiet = false;
};

int RunCommand(const RunArgs& args);
int CheckCommand(const std::string& diagram, const std::vector<std::string>& sets);
int ListCommand(const std::string& type);

// "--set a.b=3" arguments into a map; throws DiagramError on a malformed one.
std::map<std::string, std::string> ParseSets(const std::vector<std::string>& sets);

}  // namespace e2e
