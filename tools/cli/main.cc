// e2esim: the command line (docs/guide.md, "The commands"). Parses the
// arguments; each subcommand runs in its own file of this folder.
#include <CLI/CLI.hpp>
#include <cerrno>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "engine/core/Catalogue.h"
#include "engine/core/Error.h"
#include "tools/cli/Commands.h"
#include "tools/cli/Common.h"
#include "tools/cli/SweepCommon.h"
#include "tools/serve/Serve.h"

namespace {

// A Welch segment, when given: a whole number of at least 4 samples.
CLI::Validator SegmentSize() {
  return CLI::Validator(
      [](std::string& v) {
        char* end = nullptr;
        const long n = std::strtol(v.c_str(), &end, 10);
        return end && *end == '\0' && n >= 4 ? std::string()
                                             : "a segment is a positive number of at least 4 "
                                               "samples, not '" +
                                                   v + "'";
      },
      "", "SEGMENT");
}

using namespace e2e;

// Every subcommand's arguments, and the subcommand that holds them.
struct Commands {
  RunArgs run;
  std::string check_file;
  std::vector<std::string> check_sets;
  std::string list_type;
  std::string modes_file;
  std::vector<std::string> modes_sets;
  bool modes_json = false;
  std::string modes_normalize;
  std::optional<double> modes_rate;
  TfArgs tf;
  LoopArgs loop;
  BudgetArgs budget;
  LinearizeArgs lin;
  DrawArgs draw;
  SpectrumArgs asd, csd, coherence, tfestimate;
  PlotArgs plot;
  SweepArgs sweep;
  FotonArgs foton;
  std::vector<std::string> merge_parts;
  std::string merge_out;
  ServeArgs serve;
  CLI::App* serve_cmd = nullptr;
  CLI::App *run_cmd, *check_cmd, *list_cmd, *modes_cmd, *tf_cmd, *lin_cmd, *draw_cmd, *asd_cmd,
      *plot_cmd, *sweep_cmd, *merge_cmd, *foton_cmd, *loop_cmd, *budget_cmd, *csd_cmd,
      *coherence_cmd, *tfestimate_cmd;
};

void AddRun(CLI::App& app, Commands& c) {
  c.run_cmd = app.add_subcommand("run", "run a diagram in the time domain, probes to CSV");
  c.run_cmd->add_option("diagram", c.run.diagram, "diagram file")->required();
  c.run_cmd->add_option("-o,--output", c.run.output, "CSV file; - or none: standard output");
  c.run_cmd->add_option("--duration", c.run.duration, "seconds (overrides the diagram's)");
  c.run_cmd->add_option("--rate", c.run.rate, "Hz (overrides the diagram's)");
  c.run_cmd->add_option("--start", c.run.start,
                        "initial (default: the diagram's own state) or rest (the state a step "
                        "leaves unchanged, the sources held at their first values)");
  c.run_cmd->add_option("--set", c.run.sets, "NAME=VALUE: a diagram or block parameter");
  c.run_cmd->add_option("--probe", c.run.probes,
                        "SIGNAL: also record an output, box port or state (wildcards * ** ?)");
  c.run_cmd
      ->add_option("--seed", c.run.seed,
                   "the run's seed: every random source's stream derives from it")
      ->check(CLI::Validator([](std::string& v) { return SeedProblem(v); }, "0 ≤ N < 2^64"));
  c.run_cmd->add_option("--event", c.run.events,
                        "T:NAME=VALUE: set a parameter from the first step with t >= T");
  c.run_cmd->add_flag("--quiet", c.run.quiet, "no progress, no warnings");
  c.run_cmd->add_flag("--keep-partial", c.run.keep_partial,
                      "when stopped by a signal, keep the rows so far as OUTPUT.partial");
  c.run_cmd
      ->add_option("--batch", c.run.batch,
                   "identical box instances as one SIMD batch: exact (the default; the "
                   "numbers of scalar steps), fast (fused multiply-adds) or off")
      ->check(CLI::IsMember({"exact", "fast", "off"}));
  c.run_cmd->add_option("--threads", c.run.threads, "threads that share the batches' lanes")
      ->check(CLI::Range(1, 256));
  c.run_cmd->add_flag(
      "--float32", c.run.float32,
      "HDF5 output: store the probes as float32 (7 digits, lossy; a third of the size)");
  c.run_cmd->add_option("--compression", c.run.compression,
                        "HDF5 output: gzip (the default), lz4, blosc (their readers need "
                        "HDF5's filter plugin) or none");
}

// The diagram, --set and --rate: what every analysis of a model takes.
template <class Rate>
void AddModel(CLI::App* cmd, std::string& diagram, std::vector<std::string>& sets, Rate& rate) {
  cmd->add_option("diagram", diagram, "diagram file")->required();
  cmd->add_option("--set", sets, "NAME=VALUE");
  cmd->add_option("--rate", rate, "Hz (overrides the diagram's)");
}

// A band of log-spaced frequencies, and the CSV written.
template <class F, class P>
void AddBand(CLI::App* cmd, F& fmin, F& fmax, P& points, std::string& output,
             const std::string& fmin_default, const std::string& fmax_default,
             const std::string& points_doc, const std::string& output_doc) {
  cmd->add_option("--fmin", fmin, "Hz (default " + fmin_default + ")");
  cmd->add_option("--fmax", fmax, "Hz (default " + fmax_default + ")");
  cmd->add_option("--points", points, points_doc);
  cmd->add_option("-o,--output", output, output_doc);
}

void AddAnalyses(CLI::App& app, Commands& c) {
  c.check_cmd = app.add_subcommand("check", "load and schedule; print the execution order");
  c.check_cmd->add_option("diagram", c.check_file, "diagram file")->required();
  c.check_cmd->add_option("--set", c.check_sets, "NAME=VALUE");

  c.list_cmd = app.add_subcommand("list", "the primitive catalogue and the boxes of the library");
  c.list_cmd->add_option("type", c.list_type, "one primitive type or box");

  c.modes_cmd = app.add_subcommand("modes", "eigen-modes of the linearized diagram");
  AddModel(c.modes_cmd, c.modes_file, c.modes_sets, c.modes_rate);
  c.modes_cmd->add_flag("--json", c.modes_json, "one JSON object");
  c.modes_cmd->add_option("--normalize", c.modes_normalize,
                          "STATE: scale eigenvectors so this state's component is 1");

  c.tf_cmd = app.add_subcommand("tf", "transfer function from an input to an output port");
  AddModel(c.tf_cmd, c.tf.diagram, c.tf.sets, c.tf.rate);
  c.tf_cmd->add_option("--in", c.tf.in, "BLOCK.INPUT where the excitation is added");
  c.tf_cmd->add_option("--out", c.tf.out, "BLOCK.OUTPUT observed");
  AddBand(c.tf_cmd, c.tf.fmin, c.tf.fmax, c.tf.points, c.tf.output, "0.1", "100",
          "log-spaced points (default 200)", "CSV file (default: stdout)");
  c.tf_cmd->add_flag("--measure", c.tf.measure, "measure in the time domain (stepped sine)");
  c.tf_cmd->add_option("--amplitude", c.tf.amplitude,
                       "--measure: excitation amplitude (default 1)");
  c.tf_cmd->add_flag("--noise", c.tf.noise,
                     "--measure: keep the diagram's noise sources on (default: off)");
  c.tf_cmd->add_option("--settle", c.tf.settle,
                       "--measure: seconds before demodulating (default 10)");
  c.tf_cmd->add_option("--cycles", c.tf.cycles, "--measure: periods demodulated (default 20)");

  c.loop_cmd = app.add_subcommand(
      "loop", "open a loop at a connection: open-loop gain, unity-gain frequencies, margins");
  AddModel(c.loop_cmd, c.loop.diagram, c.loop.sets, c.loop.rate);
  c.loop_cmd->add_option("--open", c.loop.open, "BLOCK.INPUT: the connection into it is cut");
  AddBand(c.loop_cmd, c.loop.fmin, c.loop.fmax, c.loop.points, c.loop.output, "0.01", "Nyquist",
          "log-spaced points searched and tabulated (default 2000)",
          "CSV of L, S = 1/(1+L), T = L/(1+L)");
  c.loop_cmd->add_flag("--json", c.loop.json, "the margins as one JSON object");

  c.budget_cmd = app.add_subcommand(
      "budget", "noise budget: every noise source's ASD at a signal, and their sum");
  AddModel(c.budget_cmd, c.budget.diagram, c.budget.sets, c.budget.rate);
  c.budget_cmd->add_option("--out", c.budget.out, "SIGNAL: the signal budgeted");
  AddBand(c.budget_cmd, c.budget.fmin, c.budget.fmax, c.budget.points, c.budget.output, "0.1",
          "100, or Nyquist below it", "log-spaced points (default 200)",
          "CSV file (default: stdout)");
  c.budget_cmd->add_flag("--simulate", c.budget.simulate,
                         "also run the diagram and give the signal's ASD beside, at the run's "
                         "Welch frequencies");
  c.budget_cmd->add_option("--duration", c.budget.duration, "--simulate: seconds");
  c.budget_cmd->add_option("--start", c.budget.start, "--simulate: initial (default) or rest");
  c.budget_cmd
      ->add_option("--segment", c.budget.segment,
                   "--simulate: samples per Welch segment (default: about 8 segments)")
      ->check(SegmentSize());

  c.lin_cmd = app.add_subcommand(
      "linearize", "the linearized diagram's state space (A, B, C, D, dt) as JSON or HDF5");
  AddModel(c.lin_cmd, c.lin.diagram, c.lin.sets, c.lin.rate);
  c.lin_cmd->add_option("--in", c.lin.in, "BLOCK.INPUT: an input column of B and D (repeatable)");
  c.lin_cmd->add_option("--out", c.lin.out, "BLOCK.OUTPUT: an output row of C and D (repeatable)");
  c.lin_cmd->add_option("-o,--output", c.lin.output, "ss.json (default: stdout) or ss.h5");
}

void AddPictures(CLI::App& app, Commands& c) {
  c.draw_cmd = app.add_subcommand("draw", "a picture of the diagram (Graphviz)");
  c.draw_cmd->add_option("diagram", c.draw.diagram, "diagram file")->required();
  c.draw_cmd->add_option("-o,--output", c.draw.output,
                         "d.svg, d.png, d.pdf or d.dot (default: DOT to stdout)");
  c.draw_cmd->add_option("--depth", c.draw.depth,
                         "c.draw box instances N levels down as single nodes");
  c.draw_cmd->add_option("--set", c.draw.sets, "NAME=VALUE");

  auto spectrum = [](CLI::App* cmd, SpectrumArgs& s) {
    cmd->add_option("file", s.file, "CSV or HDF5 written by e2esim run")->required();
    cmd->add_option("-o,--output", s.output, "CSV file (default: stdout)");
    cmd->add_option("--segment", s.segment, "samples per segment (default: about 8 segments)")
        ->check(SegmentSize());
    cmd->add_option("--overlap", s.overlap, "fraction (default 0.5)");
    cmd->add_option("--window", s.window, "hann (default), hamming, blackman, rect");
    cmd->add_option("--average", s.average, "mean (default) or median of the segments");
    cmd->add_option("--detrend", s.detrend, "constant (default), linear or none, per segment");
    cmd->add_option("--settle", s.settle, "seconds dropped from the start (default 0)");
    cmd->add_option("--prewhiten", s.prewhiten,
                    "N: take N-th differences first, divide them out after (steep spectra)");
  };
  c.asd_cmd = app.add_subcommand("asd", "Welch amplitude spectral densities of a run's signals");
  spectrum(c.asd_cmd, c.asd);
  c.asd_cmd->add_option("--channels", c.asd.channels, "a,b,...: the signals (default: all)");
  c.asd_cmd->add_option("--band", c.asd.band,
                        "A:B: each signal's RMS from A to B Hz (Σ density·df over the bins "
                        "there), one line each, instead of the table");
  c.asd_cmd->add_flag("--rms", c.asd.rms,
                      "the cumulative RMS beside each ASD, integrated from high frequency down");
  struct Cross {
    const char* name;
    const char* help;
    CLI::App** cmd;
    SpectrumArgs* args;
  };
  for (const Cross& x :
       {Cross{"csd", "Welch cross spectral density of two signals", &c.csd_cmd, &c.csd},
        Cross{"coherence", "magnitude-squared coherence of two signals", &c.coherence_cmd,
              &c.coherence},
        Cross{"tfestimate", "transfer function from --x to --y estimated as Pxy/Pxx",
              &c.tfestimate_cmd, &c.tfestimate}}) {
    *x.cmd = app.add_subcommand(x.name, x.help);
    spectrum(*x.cmd, *x.args);
    (*x.cmd)->add_option("--x", x.args->x, "SIGNAL: the input")->required();
    (*x.cmd)->add_option("--y", x.args->y, "SIGNAL: the output")->required();
  }

  c.plot_cmd = app.add_subcommand("plot", "PNG of time series, ASDs or Bode plots");
  c.plot_cmd->add_option("files", c.plot.files, "CSV files of one kind")->required();
  c.plot_cmd->add_option("-o,--output", c.plot.output, "PNG file")->required();
  c.plot_cmd->add_option("--title", c.plot.title, "title");
  c.plot_cmd->add_option("--ylabel", c.plot.ylabel, "label of the y axis");
  c.plot_cmd->add_option("--columns", c.plot.columns,
                         "comma-separated columns to c.plot (default: all)");
  c.plot_cmd->add_option("--xrange", c.plot.xrange,
                         "A:B, the part of the x axis shown (default: all)");
}

void AddSweeps(CLI::App& app, Commands& c) {
  c.sweep_cmd = app.add_subcommand(
      "sweep", "run a diagram over parameter values and seeds, on threads (docs/sweeps.md)");
  AddSweepOptions(c.sweep_cmd, c.sweep);

  c.merge_cmd =
      app.add_subcommand("merge", "merge the files of one c.sweep run in parts (--members I:J)");
  c.merge_cmd->add_option("parts", c.merge_parts, "the parts' HDF5 files")->required();
  c.merge_cmd->add_option("-o,--output", c.merge_out, "the merged HDF5 file")->required();
}

void AddFoton(CLI::App& app, Commands& c) {
  c.foton_cmd = app.add_subcommand(
      "foton",
      "read CDS filter files as a Filter does; compare every design with foton's "
      "stored coefficients");
  c.foton_cmd->add_option("files", c.foton.files, "foton filter files")->required();
  c.foton_cmd
      ->add_option("--tolerance", c.foton.tolerance,
                   "largest relative difference of the responses that counts as the same "
                   "(default 1e-6)")
      ->check(CLI::Validator(
          [](std::string& v) -> std::string {
            char* end = nullptr;
            const double t = std::strtod(v.c_str(), &end);
            return std::isfinite(t) && t > 0 && end && *end == '\0'
                       ? ""
                       : "the tolerance must be a positive finite number, not " + v;
          },
          "POSITIVE", "a positive finite number"));
  c.foton_cmd->add_flag("-v,--verbose", c.foton.verbose,
                        "list every design that differs or is refused");
}

void AddServe(CLI::App& app, Commands& c) {
  c.serve_cmd = app.add_subcommand(
      "serve", "edit and run diagrams in a browser: a local page for the current folder");
  c.serve_cmd->add_option("diagram", c.serve.diagram, "the diagram the page opens first");
  c.serve_cmd->add_option("--port", c.serve.port, "port on 127.0.0.1 (default: a free one)")
      ->check(CLI::Range(0, 65535));
}

// An unknown command is named, with the ones there are; true if it was.
bool UnknownCommand(CLI::App& app, int argc, char** argv) {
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
      return true;
    }
  }
  return false;
}

// What went to standard output through stdio (check, list, modes) is
// flushed and checked too: a failed write is a failure.
int Finish(int status) {
  if (std::fflush(stdout) != 0 || std::ferror(stdout)) {
    std::cerr << "e2esim: error: cannot write standard output: " << std::strerror(errno) << "\n";
    return status == 0 ? 1 : status;
  }
  return status;
}

int Dispatch(const Commands& c) {
  if (*c.run_cmd) return Finish(RunCommand(c.run));
  if (*c.check_cmd) return Finish(CheckCommand(c.check_file, c.check_sets));
  if (*c.list_cmd) return Finish(ListCommand(c.list_type));
  if (*c.modes_cmd)
    return Finish(
        ModesCommand(c.modes_file, c.modes_sets, c.modes_rate, c.modes_json, c.modes_normalize));
  if (*c.tf_cmd) return Finish(TfCommand(c.tf));
  if (*c.lin_cmd) return Finish(LinearizeCommand(c.lin));
  if (*c.loop_cmd) return Finish(LoopCommand(c.loop));
  if (*c.budget_cmd) return Finish(BudgetCommand(c.budget));
  if (*c.draw_cmd) return Finish(DrawCommand(c.draw));
  if (*c.asd_cmd) return Finish(AsdCommand(c.asd));
  if (*c.csd_cmd) return Finish(CrossCommand(c.csd, "csd"));
  if (*c.coherence_cmd) return Finish(CrossCommand(c.coherence, "coherence"));
  if (*c.tfestimate_cmd) return Finish(CrossCommand(c.tfestimate, "tfestimate"));
  if (*c.plot_cmd) return Finish(PlotCommand(c.plot));
  if (*c.sweep_cmd) return Finish(SweepCommand(c.sweep));
  if (*c.merge_cmd) return Finish(MergeCommand(c.merge_parts, c.merge_out));
  if (*c.foton_cmd) return Finish(FotonCommand(c.foton));
  if (*c.serve_cmd) return Finish(ServeCommand(c.serve));
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  // Past a file-size limit (ulimit -f) a write fails with EFBIG and is
  // reported like any failed write, instead of the process being killed with
  // a temporary file left behind.
  std::signal(SIGXFSZ, SIG_IGN);
  CLI::App app{"e2esim — block-diagram simulation of suspended optics"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("e2esim ") + E2ESIM_VERSION);
  Commands c;
  AddRun(app, c);
  AddAnalyses(app, c);
  AddPictures(app, c);
  AddSweeps(app, c);
  AddFoton(app, c);
  AddServe(app, c);
  // A value given empty is no value: refused (not taken as the default).
  for (CLI::App* sub : app.get_subcommands([](CLI::App*) { return true; }))
    for (CLI::Option* o : sub->get_options())
      if (o->get_type_size() != 0 && !o->get_positional())
        o->check(CLI::Validator(
            [](std::string& v) {
              return v.empty() ? std::string("an empty value") : std::string();
            },
            "", "NONEMPTY"));
  if (UnknownCommand(app, argc, argv)) return 2;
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

  try {
    return Dispatch(c);
  } catch (const DiagramError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  } catch (const RunError& e) {
    std::cerr << "e2esim: error: " << Printable(e.what()) << "\n";
    return 1;
  } catch (const std::bad_alloc&) {
    std::cerr << "e2esim: error: out of memory\n";
    return 1;
  } catch (const StopRequested& e) {
    std::cerr << "e2esim: error: stopped by " << SignalName(e.signo)
              << " while building the model; no output written\n";
    return 128 + e.signo;
  } catch (const std::exception& e) {
    std::cerr << "e2esim: error: " << Printable(e.what()) << "\n";
    return 1;
  }
}
