// Reads diagram and library files with pugixml. Every element and attribute
// is checked against the format of docs/guide.md ("The diagram format"); anything else is an
// error at its line.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <pugixml.hpp>
#include <set>
#include <sstream>

#include "engine/core/ParamScope.h"
#include "engine/diagram/Diagram.h"
#include "engine/io/ReadFile.h"

#ifndef E2ESIM_BOX_DIR
#define E2ESIM_BOX_DIR "boxes"
#endif

namespace fs = std::filesystem;

namespace e2e {

std::vector<std::string> BoxPath() {
  std::vector<std::string> path{E2ESIM_BOX_DIR};
  if (const char* env = std::getenv("E2ESIM_BOX_PATH")) {
    std::stringstream in(env);
    for (std::string dir; std::getline(in, dir, ':');)
      if (!dir.empty()) path.push_back(dir);
  }
  return path;
}

std::string LibraryFileOfBox(const std::string& name) {
  for (const std::string& dir : BoxPath()) {
    std::error_code ec;
    std::vector<fs::path> files;
    for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec))
      if (it->path().extension() == ".xml" && it->is_regular_file(ec)) files.push_back(it->path());
    std::sort(files.begin(), files.end());
    for (const fs::path& file : files) {
      if (fs::file_size(file, ec) > (1u << 22) || ec) continue;
      pugi::xml_document doc;
      if (!doc.load_file(file.c_str())) continue;
      for (pugi::xml_node box : doc.document_element().children("box"))
        if (name == box.attribute("name").value()) return file.filename().string();
    }
  }
  return "";
}

namespace {

class FileReader {
 public:
  FileReader(Diagram& diagram, const std::map<std::string, std::string>* unsaved = nullptr)
      : diagram_(diagram), unsaved_(unsaved) {}

  void Read(const std::string& path, bool top, const SourceLocation& from,
            const std::string* given_text = nullptr) {
    // A file's identity: its canonical path where there is one (not for
    // standard input or a pipe).
    std::error_code ec;
    std::string canonical = path == "-" ? "-" : fs::weakly_canonical(path, ec).string();
    if (ec || canonical.empty()) canonical = path;
    for (size_t i = 0; i < reading_.size(); ++i)
      if (reading_[i] == canonical) {
        std::string cycle;
        for (size_t j = i; j < reading_.size(); ++j) cycle += shown_[j] + " → ";
        throw DiagramError(from, "'" + path + "' includes itself (" + cycle + path + ")");
      }
    if (!top && !loaded_.insert(canonical).second) return;  // read once, like an include guard
    if (top) loaded_.insert(canonical);
    if (++files_ > kMaxFiles)
      throw DiagramError(from, "more than " + std::to_string(kMaxFiles) + " files included");
    reading_.push_back(canonical);
    shown_.push_back(path);
    if (!given_text && unsaved_) {
      const auto it = unsaved_->find(canonical);
      if (it != unsaved_->end()) given_text = &it->second;
    }
    ReadText(path, top, from, given_text);
    reading_.pop_back();
    shown_.pop_back();
  }

 private:
  static constexpr int kMaxFiles = 10000;
  static constexpr std::size_t kMaxXmlBytes = std::size_t{64} << 20;  // 64 MiB

  void ReadText(const std::string& path, bool top, const SourceLocation& from,
                const std::string* given_text) {
    const std::string text = given_text ? *given_text : ReadInputFile(path, from, kMaxXmlBytes);
    for (const char c : text + '\0') {  // each file's text, then a separator
      diagram_.digest ^= static_cast<unsigned char>(c);
      diagram_.digest *= 0x100000001b3ull;
    }
    File f;
    f.path = path == "-" ? "<stdin>" : path;
    f.dir = path == "-" ? "." : fs::path(path).parent_path().string();
    if (f.dir.empty()) f.dir = ".";
    for (size_t i = 0; i < text.size(); ++i)
      if (text[i] == '\n') f.newlines.push_back(static_cast<long>(i));

    pugi::xml_document doc;
    const pugi::xml_parse_result result = doc.load_buffer(text.data(), text.size());
    if (!result)
      throw DiagramError({f.path, f.LineOf(result.offset)},
                         std::string("malformed XML: ") + result.description());
    pugi::xml_node root = doc.document_element();
    const std::string root_name = root.name();
    if (top && root_name != "diagram")
      throw DiagramError({f.path, f.LineOf(root.offset_debug())},
                         "the root element must be <diagram>, not <" + root_name + ">");
    if (!top && root_name != "library")
      throw DiagramError({f.path, f.LineOf(root.offset_debug())},
                         "an included file must be a <library>, not <" + root_name + ">");

    if (top) {
      CheckAttributes(f, root, {"name", "rate", "dt", "duration", "integrator", "substeps"});
      diagram_.top.name = root.attribute("name").as_string("diagram");
      diagram_.top.where = f.At(root);
      diagram_.top.dir = f.dir;
      diagram_.rate_where = diagram_.duration_where = f.At(root);
      if (root.attribute("rate") && root.attribute("dt"))
        throw DiagramError(f.At(root), "give either rate or dt, not both");
      if (root.attribute("rate")) diagram_.rate = root.attribute("rate").value();
      if (root.attribute("dt")) diagram_.dt = root.attribute("dt").value();
      if (root.attribute("duration")) diagram_.duration = root.attribute("duration").value();
      diagram_.integrator = root.attribute("integrator").as_string();
      diagram_.substeps = root.attribute("substeps").as_string();
      ReadBody(f, root, diagram_.top, /*is_top=*/true);
    } else {
      CheckAttributes(f, root, {"name"});
      for (pugi::xml_node n : root.children()) {
        CheckNode(f, n);
        const std::string name = n.name();
        if (name == "include")
          Include(f, n);
        else if (name == "box")
          ReadBox(f, n);
        else
          throw DiagramError(
              f.At(n), "unknown element <" + name + "> in <library> (expected <include> or <box>)");
      }
    }
  }

  struct File {
    std::string path;
    std::string dir;
    std::vector<long> newlines;
    int LineOf(std::ptrdiff_t offset) const {
      if (offset < 0) return 0;
      return 1 + static_cast<int>(std::lower_bound(newlines.begin(), newlines.end(), offset) -
                                  newlines.begin());
    }
    SourceLocation At(const pugi::xml_node& n) const { return {path, LineOf(n.offset_debug())}; }
  };

  static void CheckNode(const File& f, const pugi::xml_node& n) {
    if (n.type() == pugi::node_pcdata || n.type() == pugi::node_cdata) {
      // At the line of its first visible character.
      const std::string value = n.value();
      const size_t lead = value.find_first_not_of(" \t\r\n");
      std::string text = Trim(value);
      if (text.size() > 60) text = text.substr(0, 57) + "...";
      throw DiagramError(
          {f.path, f.LineOf(n.offset_debug() +
                            static_cast<std::ptrdiff_t>(lead == std::string::npos ? 0 : lead))},
          "unexpected text '" + text + "'");
    }
  }

  // Elements that hold nothing but attributes.
  static void CheckEmpty(const File& f, const pugi::xml_node& n) {
    for (pugi::xml_node c : n.children()) {
      CheckNode(f, c);
      if (c.type() == pugi::node_element)
        throw DiagramError(f.At(c), std::string("unexpected <") + c.name() + "> inside <" +
                                        n.name() + ">, which holds attributes only");
    }
  }

  static void CheckAttributes(const File& f, const pugi::xml_node& n,
                              std::initializer_list<const char*> allowed) {
    for (pugi::xml_attribute a : n.attributes()) {
      const bool ok = std::any_of(allowed.begin(), allowed.end(),
                                  [&](const char* s) { return std::string(s) == a.name(); });
      if (!ok) {
        std::string list;
        for (const char* s : allowed) list += std::string(list.empty() ? "" : ", ") + s;
        throw DiagramError(f.At(n), std::string("unknown attribute '") + a.name() + "' of <" +
                                        n.name() + "> (allowed: " + list + ")");
      }
    }
  }

  // "(lo, hi)", "[lo, hi]" or a mix; lo and hi numbers, inf or -inf.
  static ParamRange ReadRange(const SourceLocation& at, const std::string& param,
                              const std::string& text) {
    std::string why;
    if (std::optional<ParamRange> r = ParseRange(text, &why)) return *r;
    throw DiagramError(at, "parameter '" + param + "': range=\"" + text + "\" " + why +
                               " (write it as (lo, hi) or [lo, hi], each end open or closed; "
                               "inf for none)");
  }

  static std::string Required(const File& f, const pugi::xml_node& n, const char* attr) {
    pugi::xml_attribute a = n.attribute(attr);
    if (!a) throw DiagramError(f.At(n), std::string("<") + n.name() + "> needs " + attr + "=\"…\"");
    return a.value();
  }

  static std::string Name(const File& f, const pugi::xml_node& n) {
    const std::string name = Required(f, n, "name");
    if (!IsIdentifier(name))
      throw DiagramError(f.At(n), "'" + name + "' is not a valid name ([A-Za-z_][A-Za-z0-9_]*)");
    return name;
  }

  void Include(const File& f, const pugi::xml_node& n) {
    CheckAttributes(f, n, {"file"});
    CheckEmpty(f, n);
    const std::string file = Required(f, n, "file");
    std::vector<std::string> tried;
    std::vector<std::string> dirs{f.dir};
    for (const auto& d : BoxPath()) dirs.push_back(d);
    for (const std::string& dir : dirs) {
      const fs::path candidate =
          fs::path(file).is_absolute() ? fs::path(file) : fs::path(dir) / file;
      tried.push_back(candidate.string());
      std::error_code ec;
      if (fs::exists(candidate, ec) && !IsRegularFile(candidate) && !IsFolder(candidate))
        throw DiagramError(
            f.At(n), "include '" + file + "': '" + candidate.string() + "' is not a regular file");
      if (IsRegularFile(candidate)) {
        Read(candidate.string(), false, f.At(n));
        return;
      }
    }
    std::string list;
    for (const auto& t : tried) list += (list.empty() ? "" : ", ") + t;
    throw DiagramError(f.At(n), "include '" + file + "' not found (looked for " + list +
                                    "; add its folder to E2ESIM_BOX_PATH)");
  }

  void ReadBox(const File& f, const pugi::xml_node& n) {
    CheckAttributes(f, n, {"name"});
    auto box = std::make_shared<BoxDef>();
    box->name = Name(f, n);
    box->where = f.At(n);
    box->dir = f.dir;
    auto it = diagram_.boxes.find(box->name);
    if (it != diagram_.boxes.end())
      throw DiagramError(box->where, "box '" + box->name + "' is defined twice (first at " +
                                         it->second->where.file + ":" +
                                         std::to_string(it->second->where.line) + ")");
    ReadBody(f, n, *box, false);
    diagram_.boxes[box->name] = box;
  }

  void ReadBody(const File& f, const pugi::xml_node& parent, BoxDef& box, bool is_top) {
    const std::string where = is_top ? "<diagram>" : "<box>";
    for (pugi::xml_node n : parent.children()) {
      CheckNode(f, n);
      const std::string name = n.name();
      if (name == "param") {
        CheckAttributes(f, n, {"name", "value", "range"});
        CheckEmpty(f, n);
        box.params.push_back({Name(f, n), Required(f, n, "value"), f.At(n), {}});
        if (pugi::xml_attribute r = n.attribute("range"))
          box.params.back().range = ReadRange(f.At(n), box.params.back().name, r.value());
      } else if (name == "block") {
        CheckAttributes(f, n, {"name", "type", "rate"});
        BlockDef b{Name(f, n), Required(f, n, "type"), {}, f.At(n), f.dir, ""};
        if (n.attribute("rate")) {
          b.rate = n.attribute("rate").value();
          if (b.rate.empty()) throw DiagramError(f.At(n), "rate=\"\" gives no rate");
        }
        for (pugi::xml_node p : n.children()) {
          CheckNode(f, p);
          if (std::string(p.name()) != "param")
            throw DiagramError(f.At(p), std::string("unknown element <") + p.name() +
                                            "> in <block> (expected <param>)");
          CheckAttributes(f, p, {"name", "value"});
          CheckEmpty(f, p);
          b.params.push_back({Name(f, p), Required(f, p, "value"), f.At(p), {}});
        }
        box.blocks.push_back(std::move(b));
      } else if (name == "connect") {
        CheckAttributes(f, n, {"from", "to"});
        CheckEmpty(f, n);
        box.connects.push_back({Required(f, n, "from"), Required(f, n, "to"), f.At(n)});
      } else if (name == "probe") {
        CheckAttributes(f, n, {"name", "signal", "every", "decimate"});
        CheckEmpty(f, n);
        // name= is optional: a probe is named by its signal (a wildcard's
        // matches by their paths).
        ProbeDef p{n.attribute("name") ? Name(f, n) : "", Required(f, n, "signal"), "1", f.At(n),
                   ""};
        if (n.attribute("every")) p.every = n.attribute("every").value();
        if (n.attribute("decimate")) {
          if (n.attribute("every"))
            throw DiagramError(f.At(n),
                               "a probe takes every=\"N\" (every N-th step, as it is) "
                               "or decimate=\"N\" (filtered first), not both");
          p.decimate = n.attribute("decimate").value();
        }
        box.probes.push_back(std::move(p));
      } else if (is_top && name == "event") {
        CheckAttributes(f, n, {"time", "set"});
        CheckEmpty(f, n);
        diagram_.events.push_back({Required(f, n, "time"), Required(f, n, "set"), f.At(n)});
      } else if (!is_top && (name == "input" || name == "output" || name == "optical")) {
        CheckAttributes(f, n, {"name"});
        CheckEmpty(f, n);
        const std::string port = Name(f, n);
        // An optical port's name is its own (inputs and outputs may share one).
        for (const auto* list : {&box.inputs, &box.outputs, &box.opticals})
          for (const PortDef& other : *list)
            if (other.name == port && (name == "optical" || list == &box.opticals))
              throw DiagramError(f.At(n), "box '" + box.name + "' has a port '" + port +
                                              "' already (line " +
                                              std::to_string(other.where.line) + ")");
        (name == "input"    ? box.inputs
         : name == "output" ? box.outputs
                            : box.opticals)
            .push_back({port, f.At(n)});
      } else if (is_top && name == "include") {
        Include(f, n);
      } else if (is_top && name == "box") {
        ReadBox(f, n);
      } else {
        throw DiagramError(f.At(n), "unknown element <" + name + "> in " + where);
      }
    }
  }

  Diagram& diagram_;
  const std::map<std::string, std::string>* unsaved_;
  std::set<std::string> loaded_;
  std::vector<std::string> reading_, shown_;  // the files being read, outermost first
  int files_ = 0;
};

}  // namespace

Diagram LoadDiagram(const std::string& path) {
  Diagram d;
  FileReader reader(d);
  reader.Read(path, true, {});
  return d;
}

Diagram LoadDiagram(const std::string& path, const std::map<std::string, std::string>& unsaved) {
  Diagram d;
  FileReader reader(d, &unsaved);
  reader.Read(path, true, {});
  return d;
}

Diagram LoadDiagramText(const std::string& text, const std::string& path) {
  Diagram d;
  FileReader reader(d);
  reader.Read(path, true, {}, &text);
  return d;
}

}  // namespace e2e
