// e2esim: the command line (interface.md, "Command line").
#include <CLI/CLI.hpp>
#include <iostream>

#include "engine/Error.h"
#include "tools/Commands.h"

int main(int argc, char** argv) {
  using namespace e2e;
  CLI::App app{"e2esim — block-diagram simulation of suspended optics"};
  app.require_subcommand(1);

  RunArgs run;
  auto* run_cmd = app.add_subcommand("run", "run a diagram in the time domain, probes to CSV");
  run_cmd->add_option("diagram", run.diagram, "diagram file")->required();
  run_cmd->add_option("-o,--output", run.output, "CSV file (default: stdout)");
  run_cmd->add_option("--duration", run.duration, "seconds (overrides the diagram's)");
  run_cmd->add_option("--rate", run.rate, "Hz (overrides the diagram's)");
  run_cmd->add_option("--set", run.sets, "NAME=VALUE: a diagram or block parameter");
  run_cmd->add_option("--seed", run.seed, "added to every seed of the diagram");
  run_cmd->add_flag("--quiet", run.quiet, "no progress, no warnings");

  std::string check_file;
  std::vector<std::string> check_sets;
  auto* check_cmd = app.add_subcommand("check", "load and schedule; print the execution order");
  check_cmd->add_option("diagram", check_file, "diagram file")->required();
  check_cmd->add_option("--set", check_sets, "NAME=VALUE");

  std::string list_type;
  auto* list_cmd = app.add_subcommand("list", "the primitive catalogue");
  list_cmd->add_option("type", list_type, "one primitive type");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "e2esim: error: " << e.what() << " (see e2esim --help)\n";
    return 2;
  }

  try {
    if (*run_cmd) return RunCommand(run);
    if (*check_cmd) return CheckCommand(check_file, check_sets);
    if (*list_cmd) return ListCommand(list_type);
  } catch (const DiagramError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "e2esim: error: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "e2esim: error: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
