#include "engine/model/Builder.h"

#include <fmt/format.h>

#include <filesystem>

namespace e2e {

std::string ExactText(double v) { return fmt::format("{}", v); }

namespace {
SourceLocation At(const char* file, int line) { return {file ? file : "", line}; }
}  // namespace

DiagramBuilder::DiagramBuilder(std::string name, const char* file, int line) : file_(file) {
  diagram_.top.name = std::move(name);
  diagram_.top.where = At(file, line);
  diagram_.top.dir = std::filesystem::current_path().string();
  diagram_.rate_where = diagram_.duration_where = At(file, line);
}

DiagramBuilder& DiagramBuilder::Rate(double hz) {
  diagram_.rate = ExactText(hz);
  return *this;
}

DiagramBuilder& DiagramBuilder::Duration(double seconds) {
  diagram_.duration = ExactText(seconds);
  return *this;
}

DiagramBuilder& DiagramBuilder::Param(const std::string& name, const std::string& value,
                                      const char* file, int line) {
  diagram_.top.params.push_back({name, value, At(file, line), {}});
  return *this;
}

DiagramBuilder& DiagramBuilder::Param(const std::string& name, double value, const char* file,
                                      int line) {
  return Param(name, ExactText(value), file, line);
}

DiagramBuilder& DiagramBuilder::Include(const std::string& library, const char* file, int line) {
  // The loader's own reading of <include>: the same search, the same checks.
  const std::string text =
      "<diagram name=\"include\"><include file=\"" + library + "\"/></diagram>";
  const std::string here = (std::filesystem::current_path() / "builder.xml").string();
  Diagram read;
  try {
    read = LoadDiagramText(text, here);
  } catch (const DiagramError& e) {
    throw DiagramError(At(file, line), e.what());
  }
  for (auto& [name, box] : read.boxes) diagram_.boxes[name] = box;
  diagram_.digest ^= read.digest;
  return *this;
}

DiagramBuilder::BlockRef DiagramBuilder::Add(const std::string& name, const std::string& type,
                                             const char* file, int line) {
  BlockDef b;
  b.name = name;
  b.type = type;
  b.where = At(file, line);
  b.dir = diagram_.top.dir;
  diagram_.top.blocks.push_back(std::move(b));
  return BlockRef(*this, diagram_.top.blocks.size() - 1);
}

DiagramBuilder::BlockRef& DiagramBuilder::BlockRef::Set(const std::string& param,
                                                        const std::string& value, const char* file,
                                                        int line) {
  d_.diagram_.top.blocks[index_].params.push_back({param, value, At(file, line), {}});
  return *this;
}

DiagramBuilder::BlockRef& DiagramBuilder::BlockRef::Set(const std::string& param, double value,
                                                        const char* file, int line) {
  return Set(param, ExactText(value), file, line);
}

DiagramBuilder::BlockRef& DiagramBuilder::BlockRef::Rate(const std::string& hz) {
  d_.diagram_.top.blocks[index_].rate = hz;
  return *this;
}

DiagramBuilder& DiagramBuilder::Connect(const std::string& from, const std::string& to,
                                        const char* file, int line) {
  diagram_.top.connects.push_back({from, to, At(file, line)});
  return *this;
}

DiagramBuilder& DiagramBuilder::Probe(const std::string& name, const std::string& signal,
                                      long every, const char* file, int line) {
  diagram_.top.probes.push_back({name, signal, std::to_string(every), At(file, line), ""});
  return *this;
}

DiagramBuilder& DiagramBuilder::Event(double time, const std::string& set, const char* file,
                                      int line) {
  diagram_.events.push_back({ExactText(time), set, At(file, line)});
  return *this;
}

Model DiagramBuilder::Build(const Catalogue& primitives, const ModelOptions& options) const {
  return BuildModel(diagram_, file_, primitives, options);
}

}  // namespace e2e
