// e2esim: the command line (docs/guide.md, "The commands"). Parses the
// arguments; each subcommand runs in its own file of this folder.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <iostream>

#include "engine/core/Catalogue.h"
#include "engine/core/Error.h"
#include "tools/cli/Commands.h"
#include "tools/cli/SweepCommon.h"

int main(int argc, char** argv) {
  using namespace e2e;
  // Past a file-size limit (ulimit -f) a write fails with EFBIG and is
  // reported like any failed write, instead of the process being killed with
  // a temporary file left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"e2esim — block-diagram simulation of suspended optics"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("e2esim ") + E2ESIM_VERSION);

  RunArgs run;
  auto* run_cmd = app.add_subcommand("run", "run a diagram in the time domain, probes to CSV");
  run_cmd->add_option("diagram", run.diagram, "diagram file")->required();
  run_cmd->add_option("-o,--output", run.output, "CSV file; - or none: standard output");
  run_cmd->add_option("--duration", run.duration, "seconds (overrides the diagram's)");
  run_cmd->add_option("--rate", run.rate, "Hz (overrides the diagram's)");
  run_cmd->add_option("--set", run.sets, "NAME=VALUE: a diagram or block parameter");
  run_cmd->add_option("--probe", run.probes,
                      "SIGNAL: also record an output, box port or state (wildcards * ** ?)");
  run_cmd
      ->add_option("--seed", run.seed,
                   "the run's seed: every random source's stream derives from it")
      ->check(CLI::Validator(
          [](std::string& v) {
            return v.empty() || v[0] == '-' ? std::string("must be a whole number from 0 up")
                                            : std::string();
          },
          "N ≥ 0"));
  run_cmd->add_option("--event", run.events,
                      "T:NAME=VALUE: set a parameter from the first step with t >= T");
  run_cmd->add_flag("--quiet", run.quiet, "no progress, no warnings");
  run_cmd->add_flag("--keep-partial", run.keep_partial,
                    "when stopped by a signal, keep the rows so far as OUTPUT.partial");
  run_cmd
      ->add_option("--batch", run.batch,
                   "identical box instances as one SIMD batch: exact (the default; the "
                   "numbers of scalar steps), fast (fused multiply-adds) or off")
      ->check(CLI::IsMember({"exact", "fast", "off"}));
  run_cmd->add_option("--threads", run.threads, "threads that share the batches' lanes")
      ->check(CLI::Range(1, 256));
  run_cmd->add_flag(
      "--float32", run.float32,
      "HDF5 output: store the probes as float32 (7 digits, lossy; a third of the size)");

  std::string check_file;
  std::vector<std::string> check_sets;
  auto* check_cmd = app.add_subcommand("check", "load and schedule; print the execution order");
  check_cmd->add_option("diagram", check_file, "diagram file")->required();
  check_cmd->add_option("--set", check_sets, "NAME=VALUE");

  std::string list_type;
  auto* list_cmd = app.add_subcommand("list", "the primitive catalogue");
  list_cmd->add_option("type", list_type, "one primitive type");

  std::string modes_file;
  std::vector<std::string> modes_sets;
  bool modes_json = false;
  auto* modes_cmd = app.add_subcommand("modes", "eigen-modes of the linearized diagram");
  modes_cmd->add_option("diagram", modes_file, "diagram file")->required();
  modes_cmd->add_flag("--json", modes_json, "one JSON object");
  modes_cmd->add_option("--set", modes_sets, "NAME=VALUE");
  std::string modes_normalize;
  modes_cmd->add_option("--normalize", modes_normalize,
                        "STATE: scale eigenvectors so this state's component is 1");

  TfArgs tf;
  auto* tf_cmd = app.add_subcommand("tf", "transfer function from an input to an output port");
  tf_cmd->add_option("diagram", tf.diagram, "diagram file")->required();
  tf_cmd->add_option("--in", tf.in, "BLOCK.INPUT where the excitation is added");
  tf_cmd->add_option("--out", tf.out, "BLOCK.OUTPUT observed");
  tf_cmd->add_option("--fmin", tf.fmin, "Hz (default 0.1)");
  tf_cmd->add_option("--fmax", tf.fmax, "Hz (default 100)");
  tf_cmd->add_option("--points", tf.points, "log-spaced points (default 200)");
  tf_cmd->add_option("-o,--output", tf.output, "CSV file (default: stdout)");
  tf_cmd->add_flag("--measure", tf.measure, "measure in the time domain (stepped sine)");
  tf_cmd->add_option("--amplitude", tf.amplitude, "--measure: excitation amplitude (default 1)");
  tf_cmd->add_flag("--noise", tf.noise,
                   "--measure: keep the diagram's noise sources on (default: off)");
  tf_cmd->add_option("--settle", tf.settle, "--measure: seconds before demodulating (default 10)");
  tf_cmd->add_option("--cycles", tf.cycles, "--measure: periods demodulated (default 20)");
  tf_cmd->add_option("--set", tf.sets, "NAME=VALUE");

  LinearizeArgs lin;
  auto* lin_cmd = app.add_subcommand(
      "linearize", "the linearized diagram's state space (A, B, C, D, dt) as JSON or HDF5");
  lin_cmd->add_option("diagram", lin.diagram, "diagram file")->required();
  lin_cmd->add_option("--in", lin.in, "BLOCK.INPUT: an input column of B and D (repeatable)");
  lin_cmd->add_option("--out", lin.out, "BLOCK.OUTPUT: an output row of C and D (repeatable)");
  lin_cmd->add_option("-o,--output", lin.output, "ss.json (default: stdout) or ss.h5");
  lin_cmd->add_option("--set", lin.sets, "NAME=VALUE");

  DrawArgs draw;
  auto* draw_cmd = app.add_subcommand("draw", "a picture of the diagram (Graphviz)");
  draw_cmd->add_option("diagram", draw.diagram, "diagram file")->required();
  draw_cmd->add_option("-o,--output", draw.output,
                       "d.svg, d.png, d.pdf or d.dot (default: DOT to stdout)");
  draw_cmd->add_option("--depth", draw.depth, "draw box instances N levels down as single nodes");
  draw_cmd->add_option("--set", draw.sets, "NAME=VALUE");

  AsdArgs asd;
  auto* asd_cmd =
      app.add_subcommand("asd", "Welch amplitude spectral densities of a run's columns");
  asd_cmd->add_option("run", asd.run, "CSV written by e2esim run")->required();
  asd_cmd->add_option("-o,--output", asd.output, "CSV file (default: stdout)");
  asd_cmd->add_option("--segment", asd.segment, "samples per segment (default: about 8 segments)");
  asd_cmd->add_option("--overlap", asd.overlap, "fraction (default 0.5)");
  asd_cmd->add_option("--window", asd.window, "hann (default), hamming, blackman, rect");

  PlotArgs plot;
  auto* plot_cmd = app.add_subcommand("plot", "PNG of time series, ASDs or Bode plots");
  plot_cmd->add_option("files", plot.files, "CSV files of one kind")->required();
  plot_cmd->add_option("-o,--output", plot.output, "PNG file")->required();
  plot_cmd->add_option("--title", plot.title, "title");
  plot_cmd->add_option("--ylabel", plot.ylabel, "label of the y axis");
  plot_cmd->add_option("--columns", plot.columns, "comma-separated columns to plot (default: all)");
  plot_cmd->add_option("--xrange", plot.xrange, "A:B, the part of the x axis shown (default: all)");

  SweepArgs sweep;
  auto* sweep_cmd = app.add_subcommand(
      "sweep", "run a diagram over parameter values and seeds, on threads (docs/sweeps.md)");
  AddSweepOptions(sweep_cmd, sweep);

  std::vector<std::string> merge_parts;
  std::string merge_out;
  auto* merge_cmd =
      app.add_subcommand("merge", "merge the files of one sweep run in parts (--members I:J)");
  merge_cmd->add_option("parts", merge_parts, "the parts' HDF5 files")->required();
  merge_cmd->add_option("-o,--output", merge_out, "the merged HDF5 file")->required();

  // An unknown command is named, with the ones there are.
  if (argc > 1 && argv[1][0] != '-') {
    std::vector<std::string> names;
    for (const CLI::App* sub : app.get_subcommands({})) names.push_back(sub->get_name());
    if (std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ", ") + n;
      const std::string near = NearestName(argv[1], names);
      std::cerr << "e2esim: error: unknown command '" << Printable(argv[1])
                << "' (commands: " << list << ")"
                << (near.empty() ? "" : "; did you mean '" + near + "'?") << "\n";
      return 2;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "e2esim: error: " << Printable(e.what()) << " (see e2esim --help)\n";
    return 2;
  }

  // What went to standard output through stdio (check, list, modes) is
  // flushed and checked too: a failed write is a failure.
  auto finish = [](int status) {
    if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
      std::cerr << "e2esim: error: cannot write standard output: " << std::strerror(errno) << "\n";
      return status == 0 ? 1 : status;
    }
    return status;
  };
  try {
    if (*run_cmd) return finish(RunCommand(run));
    if (*check_cmd) return finish(CheckCommand(check_file, check_sets));
    if (*list_cmd) return finish(ListCommand(list_type));
    if (*modes_cmd)
      return finish(ModesCommand(modes_file, modes_sets, modes_json, modes_normalize));
    if (*tf_cmd) return finish(TfCommand(tf));
    if (*lin_cmd) return finish(LinearizeCommand(lin));
    if (*draw_cmd) return finish(DrawCommand(draw));
    if (*asd_cmd) return finish(AsdCommand(asd));
    if (*plot_cmd) return finish(PlotCommand(plot));
    if (*sweep_cmd) return finish(SweepCommand(sweep));
    if (*merge_cmd) return finish(MergeCommand(merge_parts, merge_out));
  } catch (const DiagramError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "e2esim: error: " << Printable(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "e2esim: error: out of memory\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "e2esim: error: " << Printable(e.what()) << "\n";
    return 1;
  }
  return 2;
}
