// e2esim draw: a picture of the diagram, through Graphviz.
//
// The DOT text is made here: a node per block, labelled with its name and
// type; a cluster per box instance, nested as the boxes are, labelled with
// the instance's name and box type; an edge per connection, labelled
// "output → input" with the ports' names, dashed where the receiving block
// does not read that input directly (no feedthrough: the edge cannot close
// an algebraic loop). With --depth N the box instances N levels down are
// drawn as single nodes and the connections inside them are left out.
// -o x.dot writes the text; x.svg, x.png, x.pdf run Graphviz's dot on it.
#include <fmt/format.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cstdio>
#include <fstream>
#include <functional>
#include <map>
#include <set>

#include "engine/io/ReadFile.h"
#include "tools/cli/Common.h"
#include "tools/cli/Output.h"

extern char** environ;

namespace e2e {

namespace {

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (c == '\n') {
      out += "\\n";
      continue;
    }
    out += c;
  }
  return out + "\"";
}

std::string Parent(const std::string& path) {
  const auto dot = path.rfind('.');
  return dot == std::string::npos ? "" : path.substr(0, dot);
}

}  // namespace

std::string DiagramDot(const Model& m, int depth) {
  // The node each block is drawn as: itself, or its box instance at the
  // collapsing depth.
  auto node_of = [&](const std::string& path) {
    // The instance at depth `depth` is the first depth + 1 dotted parts.
    if (depth < 0) return path;
    size_t end = 0;
    for (int d = 0; d <= depth; ++d) {
      end = path.find('.', end == 0 && d == 0 ? 0 : end + 1);
      if (end == std::string::npos) return path;  // not that deep: the block itself
    }
    return path.substr(0, end);
  };
  std::map<std::string, std::string> labels;  // node → label
  std::map<std::string, std::string> parent;  // node → its cluster ("" top)
  for (const FlatBlock& fb : m.blocks) {
    const std::string n = node_of(fb.path);
    if (n == fb.path) {
      const auto dot = fb.path.rfind('.');
      // A continuous group in the place of a box instance is that box.
      auto t = m.box_types.find(n);
      const std::string type = fb.type == "ContinuousGroup" && t != m.box_types.end()
                                   ? t->second + " (continuous group)"
                                   : fb.type;
      labels[n] = (dot == std::string::npos ? fb.path : fb.path.substr(dot + 1)) + "\n" + type;
    } else {
      const auto dot = n.rfind('.');
      auto t = m.box_types.find(n);
      labels[n] = (dot == std::string::npos ? n : n.substr(dot + 1)) + "\n" +
                  (t == m.box_types.end() ? "box" : t->second);
    }
    parent[n] = Parent(n);
  }
  // Clusters: every box instance above the collapsing depth that holds a node.
  std::map<std::string, std::vector<std::string>> children;  // cluster → nodes
  std::map<std::string, std::set<std::string>> subclusters;  // cluster → clusters
  for (const auto& [n, p] : parent) {
    children[p].push_back(n);
    for (std::string c = p; !c.empty(); c = Parent(c)) subclusters[Parent(c)].insert(c);
  }
  std::string out = "digraph " + Quoted(m.name) +
                    " {\n  rankdir=LR;\n  node [shape=box, fontname=\"Helvetica\"];\n"
                    "  edge [fontname=\"Helvetica\", fontsize=9];\n";
  std::function<void(const std::string&, int)> emit = [&](const std::string& cluster, int indent) {
    const std::string pad(indent, ' ');
    for (const std::string& sub : subclusters[cluster]) {
      const auto t = m.box_types.find(sub);
      const auto dot = sub.rfind('.');
      out += pad + "subgraph " + Quoted("cluster_" + sub) + " {\n" + pad + "  label=" +
             Quoted((dot == std::string::npos ? sub : sub.substr(dot + 1)) + " (" +
                    (t == m.box_types.end() ? "box" : t->second) + ")") +
             ";\n";
      emit(sub, indent + 2);
      out += pad + "}\n";
    }
    for (const std::string& n : children[cluster])
      out += pad + Quoted(n) + " [label=" + Quoted(labels[n]) + "];\n";
  };
  emit("", 2);
  for (const FlatBlock& fb : m.blocks) {
    const std::string to = node_of(fb.path);
    for (size_t i = 0; i < fb.drivers.size(); ++i) {
      const SignalRef d = fb.drivers[i];
      if (!d.connected()) continue;
      const FlatBlock& from_block = m.blocks[d.block];
      const std::string from = node_of(from_block.path);
      if (from == to && to != fb.path) continue;  // inside a collapsed box
      out += "  " + Quoted(from) + " -> " + Quoted(to) + " [label=" +
             Quoted(from_block.block->outputs()[d.port].name + " → " + fb.block->inputs()[i].name) +
             (fb.block->ReadsDirectly(static_cast<int>(i)) ? "" : ", style=dashed") + "];\n";
    }
  }
  return out + "}\n";
}

int DrawCommand(const DrawArgs& a) {
  if (a.depth < -1) throw DiagramError({}, "--depth must be 0 or more");
  Model m = LoadWithStandardPrimitives(a.diagram, AnalysisOptions(a.sets));
  const std::string dot = DiagramDot(m, a.depth);
  std::string format;
  if (const auto p = a.output.rfind('.'); p != std::string::npos) format = a.output.substr(p + 1);
  for (char& c : format) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (a.output.empty() || a.output == "-" || format == "dot" || format == "gv") {
    OutputTarget out(a.output);
    out.Write(dot);
    out.Commit();
    return 0;
  }
  if (format != "svg" && format != "png" && format != "pdf")
    throw DiagramError(AtSetting("output"), "'" + a.output +
                                                "': the picture is .svg, .png or .pdf (or .dot for "
                                                "the Graphviz text)");
  OutputTarget out(a.output, OutputTarget::Kind::kFile);
  // Graphviz reads the text from a file beside the result and writes the
  // picture to the result's temporary name.
  const std::string text = out.temp_path() + ".dot";
  {
    std::ofstream f(text);
    f << dot;
    if (!f.flush()) throw RunError("cannot write '" + text + "'");
  }
  const std::string flag = "-T" + format;
  const char* argv[] = {"dot", flag.c_str(), text.c_str(), "-o", out.temp_path().c_str(), nullptr};
  pid_t pid = 0;
  const int spawned =
      posix_spawnp(&pid, "dot", nullptr, nullptr, const_cast<char**>(argv), environ);
  int status = 0;
  if (spawned == 0) waitpid(pid, &status, 0);
  std::remove(text.c_str());
  if (spawned != 0)
    throw RunError(
        "Graphviz's dot is not installed (Debian: apt-get install graphviz); "
        "-o FILE.dot writes the text instead");
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw RunError(fmt::format("Graphviz's dot failed (status {})", WEXITSTATUS(status)));
  out.Commit();
  return 0;
}

}  // namespace e2e
