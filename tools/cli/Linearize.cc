// e2esim linearize: the state space of the linearized diagram as data, for
// python-control, Matlab and Octave:
//
//   x[k+1] = A·x[k] + B·u[k],  y[k] = C·x[k] + D·u[k],  dt = 1/rate
//
// JSON (default, to standard output) or HDF5 (-o ss.h5): A B C D as
// row-major matrices, dt, rate, and the names of states, inputs, outputs.
#include "engine/analysis/Linearize.h"

#include <fmt/format.h>

#include <cctype>
#include <string>

#include "engine/io/Hdf5.h"
#include "tools/cli/Common.h"
#include "tools/cli/Output.h"

namespace e2e {

namespace {

std::string JsonMatrix(const Eigen::MatrixXd& m) {
  std::string out = "[";
  for (int i = 0; i < m.rows(); ++i) {
    out += i ? ",\n    [" : "\n    [";
    for (int j = 0; j < m.cols(); ++j) out += (j ? ", " : "") + JsonNumber(m(i, j));
    out += "]";
  }
  return out + (m.rows() ? "\n  ]" : "]");
}

std::string JsonNames(const std::vector<std::string>& names) {
  std::string out = "[";
  for (size_t i = 0; i < names.size(); ++i) out += (i ? ", " : "") + JsonString(names[i]);
  return out + "]";
}

Hdf5Matrix ToHdf5(const std::string& name, const Eigen::MatrixXd& m) {
  Hdf5Matrix h{name, static_cast<size_t>(m.rows()), static_cast<size_t>(m.cols()), {}};
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) h.values.push_back(m(i, j));
  return h;
}

}  // namespace

int LinearizeCommand(const LinearizeArgs& a) {
  Model m = LoadWithStandardPrimitives(a.diagram, AnalysisOptions(a.sets, a.rate));
  std::vector<std::vector<std::pair<int, int>>> inputs;
  std::vector<SignalRef> outputs;
  for (const std::string& in : a.in) {
    try {
      inputs.push_back(RequireInput(m, in));
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, "--in: " + std::string(e.what()));
    }
  }
  for (const std::string& out : a.out) {
    try {
      outputs.push_back(RequireOutput(m, out));
    } catch (const std::invalid_argument& e) {
      throw DiagramError({}, "--out: " + std::string(e.what()));
    }
  }
  const bool hdf5 = HasHdf5Extension(a.output);
  OutputTarget target(a.output, hdf5 ? OutputTarget::Kind::kFile : OutputTarget::Kind::kStream);
  const LinearModel lin = Linearize(m, inputs, outputs);
  if (hdf5) {
    WriteHdf5Arrays(
        target.temp_path(),
        {ToHdf5("A", lin.A), ToHdf5("B", lin.B), ToHdf5("C", lin.C), ToHdf5("D", lin.D)},
        {{"states", lin.state_names}, {"inputs", a.in}, {"outputs", a.out}},
        {{"dt", 1 / lin.rate}, {"rate", lin.rate}}, target.shown());
  } else {
    target.Write(fmt::format(
        "{{\n  \"model\": {},\n  \"rate\": {},\n  \"dt\": {},\n  \"states\": {},\n  \"inputs\": "
        "{},\n  \"outputs\": {},\n  \"A\": {},\n  \"B\": {},\n  \"C\": {},\n  \"D\": {}\n}}\n",
        JsonString(m.name), JsonNumber(lin.rate), JsonNumber(1 / lin.rate),
        JsonNames(lin.state_names), JsonNames(a.in), JsonNames(a.out), JsonMatrix(lin.A),
        JsonMatrix(lin.B), JsonMatrix(lin.C), JsonMatrix(lin.D)));
  }
  target.Commit();
  return 0;
}

}  // namespace e2e
