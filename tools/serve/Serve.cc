// The HTTP side of e2esim serve (cpp-httplib): who may ask (loopback, the
// Host it was started as, the token), which files it reads and writes (under
// the folder it was started in), and the one program it runs (itself).
#include "tools/serve/Serve.h"

#include <fcntl.h>
#include <httplib.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <pugixml.hpp>
#include <random>
#include <set>
#include <sstream>
#include <thread>

#include "engine/core/Error.h"
#include "engine/diagram/Diagram.h"
#include "engine/io/ReadFile.h"
#include "engine/io/Series.h"
#include "primitives/Registry.h"
#include "primitives/support/Sample.h"
#include "tools/serve/Assets.h"
#include "tools/serve/Edit.h"
#include "tools/serve/View.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace e2e {

namespace {

std::string RandomToken() {
  std::random_device device;
  std::string token;
  static const char* hex = "0123456789abcdef";
  for (int i = 0; i < 24; ++i) {
    const unsigned v = device() & 0xff;
    token += hex[v >> 4];
    token += hex[v & 15];
  }
  return token;
}

bool SameToken(const std::string& a, const std::string& b) {
  if (a.size() != b.size()) return false;
  unsigned char diff = 0;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i]);
  return diff == 0;
}

std::string CookieToken(const std::string& cookies) {
  std::stringstream in(cookies);
  for (std::string c; std::getline(in, c, ';');) {
    const auto start = c.find_first_not_of(' ');
    if (start == std::string::npos) continue;
    c = c.substr(start);
    if (c.rfind("e2esim_token=", 0) == 0) return c.substr(13);
  }
  return "";
}

// A refusal the page shows as it is.
struct Refused : std::runtime_error {
  Refused(int status, const std::string& message) : std::runtime_error(message), status(status) {}
  int status;
};

// The children running (runs and analyses): ended when the server is asked
// to end, so that no request waits for one; none is started after that.
struct Children {
  std::mutex mutex;
  std::set<pid_t> running;
  bool ending = false;

  void EndAll() {
    std::lock_guard<std::mutex> lock(mutex);
    ending = true;
    for (pid_t pid : running) kill(pid, SIGTERM);
  }
};
Children children;

// `exe` with `args` as a child, its standard output and error to the pipes
// returned in *out and *err (no shell; the signals the server blocks are
// unblocked for it).
pid_t Spawn(const std::string& exe, const std::vector<std::string>& args, int* out, int* err) {
  std::lock_guard<std::mutex> lock(children.mutex);
  if (children.ending) throw Refused(503, "e2esim serve is ending");
  int o[2], e[2];
  if (pipe(o) != 0) throw Refused(500, "cannot start e2esim (pipe)");
  if (pipe(e) != 0) {
    close(o[0]);
    close(o[1]);
    throw Refused(500, "cannot start e2esim (pipe)");
  }
  std::vector<const char*> argv{exe.c_str()};
  for (const std::string& a : args) argv.push_back(a.c_str());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid < 0) throw Refused(500, "cannot start e2esim (fork)");
  if (pid == 0) {
    sigset_t none;
    sigemptyset(&none);
    sigprocmask(SIG_SETMASK, &none, nullptr);
    dup2(o[1], 1);
    dup2(e[1], 2);
    close(o[0]);
    close(e[0]);
    close(o[1]);
    close(e[1]);
    execv(exe.c_str(), const_cast<char* const*>(argv.data()));
    _exit(127);
  }
  close(o[1]);
  close(e[1]);
  *out = o[0];
  *err = e[0];
  children.running.insert(pid);
  return pid;
}

// Reads both pipes to their ends, each piece to its callback.
template <class Out, class Err>
void Drain(int out, int err, Out on_out, Err on_err) {
  pollfd fds[2] = {{out, POLLIN, 0}, {err, POLLIN, 0}};
  char buffer[1 << 16];
  int open = 2;
  while (open > 0) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) continue;
      break;
    }
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const ssize_t n = read(fds[i].fd, buffer, sizeof buffer);
      if (n <= 0) {
        close(fds[i].fd);
        fds[i].fd = -1;
        --open;
        continue;
      }
      if (i == 0)
        on_out(buffer, static_cast<std::size_t>(n));
      else
        on_err(buffer, static_cast<std::size_t>(n));
    }
  }
}

int ExitStatus(pid_t pid) {
  {
    // Forgotten before it is reaped: its pid is never signalled once
    // another process may have it.
    std::lock_guard<std::mutex> lock(children.mutex);
    children.running.erase(pid);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// e2esim with `args` to its end: its standard output, or a Refused with
// what it wrote to standard error (its own `file:line: error: …`).
std::string Capture(const std::string& exe, const std::vector<std::string>& args) {
  int out = -1, err = -1;
  const pid_t pid = Spawn(exe, args, &out, &err);
  std::string text, errors;
  Drain(
      out, err, [&](const char* p, std::size_t n) { text.append(p, n); },
      [&](const char* p, std::size_t n) {
        if (errors.size() < 65536) errors.append(p, n);
      });
  const int status = ExitStatus(pid);
  if (status != 0) {
    while (!errors.empty() && errors.back() == '\n') errors.pop_back();
    throw Refused(status == 2 ? 400 : 500,
                  errors.empty() ? "e2esim " + args[0] + " failed" : errors);
  }
  return text;
}

// `v` written so that reading it back gives `v` again.
std::string ExactText(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// A CSV as e2esim writes it: the header's names and the rows.
json CsvJson(const std::string& text) {
  json columns = json::array(), rows = json::array();
  std::stringstream in(text);
  std::string line;
  if (std::getline(in, line)) {
    std::stringstream header(line);
    for (std::string cell; std::getline(header, cell, ',');) columns.push_back(cell);
  }
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    json row = json::array();
    std::stringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      row.push_back(end && *end == '\0' && std::isfinite(v) ? json(v) : json(nullptr));
    }
    rows.push_back(row);
  }
  return {{"columns", columns}, {"data", rows}};
}

// One run of the diagram: `e2esim run FILE` as a child, its CSV read as it
// comes, thinned to about kPoints rows for the plots.
class Run {
 public:
  static constexpr int kPoints = 4000;

  // The rows are also written whole to `csv` (for the ASD of the run).
  Run(const std::string& exe, const std::string& file, double duration, const std::string& csv)
      : duration_(duration), csv_(csv) {
    int out = -1, err = -1;
    pid_ = Spawn(exe, {"run", file, "--duration", ExactText(duration), "--quiet"}, &out, &err);
    reader_ = std::thread([this, out, err] { Read(out, err); });
  }
  const std::string& csv() const { return csv_; }
  bool finished() {
    std::lock_guard<std::mutex> lock(mutex_);
    return finished_ && status_ == 0;
  }
  ~Run() {
    Stop();
    if (reader_.joinable()) reader_.join();
  }

  void Stop() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!finished_) kill(pid_, SIGTERM);
  }

  json Status(std::size_t since) {
    std::lock_guard<std::mutex> lock(mutex_);
    json s;
    s["state"] = !finished_ ? "running" : status_ == 0 ? "done" : "failed";
    s["status"] = status_;
    s["stderr"] = stderr_;
    s["progress"] = duration_ > 0 ? std::min(1.0, last_t_ / duration_) : 0.0;
    s["columns"] = columns_;
    s["rows"] = rows_.size();
    json rows = json::array();
    for (std::size_t i = since; i < rows_.size(); ++i) rows.push_back(rows_[i]);
    s["data"] = rows;
    s["since"] = since;
    return s;
  }

 private:
  void Line(const std::string& line) {
    std::vector<double> values;
    std::vector<std::string> names;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, ',');) names.push_back(cell);
    std::lock_guard<std::mutex> lock(mutex_);
    if (columns_.empty()) {
      columns_ = names;
      return;
    }
    for (const std::string& n : names) {
      char* end = nullptr;
      const double v = std::strtod(n.c_str(), &end);
      values.push_back(end && *end == '\0' ? v : NAN);
    }
    if (values.empty()) return;
    last_t_ = values[0];
    if (values[0] + 1e-12 < next_t_) return;
    next_t_ = values[0] + duration_ / kPoints;
    rows_.push_back(std::move(values));
  }

  void Read(int out, int err) {
    std::ofstream copy(csv_, std::ios::binary);
    std::string pending;
    Drain(
        out, err,
        [&](const char* p, std::size_t n) {
          copy.write(p, static_cast<std::streamsize>(n));
          pending.append(p, n);
          std::size_t start = 0;
          for (std::size_t nl; (nl = pending.find('\n', start)) != std::string::npos;
               start = nl + 1)
            Line(pending.substr(start, nl - start));
          pending.erase(0, start);
        },
        [&](const char* p, std::size_t n) {
          std::lock_guard<std::mutex> lock(mutex_);
          if (stderr_.size() < 65536) stderr_.append(p, n);
        });
    copy.close();
    // Wait for its end without reaping it (its pid is not given to another
    // process while Stop may still signal it), then reap it under the lock.
    siginfo_t info;
    while (waitid(P_PID, static_cast<id_t>(pid_), &info, WEXITED | WNOWAIT) != 0 &&
           errno == EINTR) {
    }
    std::lock_guard<std::mutex> lock(mutex_);
    status_ = ExitStatus(pid_);
    finished_ = true;
  }

  double duration_;
  std::string csv_;
  pid_t pid_ = -1;
  std::thread reader_;
  std::mutex mutex_;
  bool finished_ = false;
  int status_ = 0;
  std::string stderr_;
  std::vector<std::string> columns_;
  std::vector<std::vector<double>> rows_;
  double last_t_ = 0, next_t_ = 0;
};

class Editor {
 public:
  Editor(std::string root, std::string exe) : root_(std::move(root)), exe_(std::move(exe)) {
    std::string pattern = (fs::temp_directory_path() / "e2esim-serve-XXXXXX").string();
    if (!mkdtemp(pattern.data())) throw RunError("cannot make a temporary folder");
    temp_ = pattern;
  }
  const std::string& temp() const { return temp_; }
  ~Editor() {
    run_.reset();
    std::error_code ec;
    fs::remove_all(temp_, ec);
  }

  // `name` as the page gives it (relative to the folder), checked to stay
  // inside it: its canonical path.
  std::string Inside(const std::string& name) const {
    if (name.empty()) throw Refused(400, "no file named");
    if (name.find('\0') != std::string::npos) throw Refused(400, "a bad file name");
    std::error_code ec;
    const fs::path path = fs::path(name).is_absolute() ? fs::path(name) : fs::path(root_) / name;
    const std::string canonical = fs::weakly_canonical(path, ec).string();
    if (ec || canonical.size() <= root_.size() || canonical.compare(0, root_.size(), root_) != 0 ||
        canonical[root_.size()] != '/')
      throw Refused(403, name + ": outside the folder e2esim serve was started in (" + root_ + ")");
    return canonical;
  }

  std::string Diagram(const std::string& name) const {
    const std::string path = Inside(name);
    if (fs::path(path).extension() != ".xml") throw Refused(403, name + ": not a diagram (.xml)");
    if (!IsRegularFile(path)) throw Refused(404, name + ": no such file");
    return path;
  }

  json Level(const std::string& name, const std::string& at) {
    const std::string file = Diagram(name);
    std::lock_guard<std::mutex> lock(mutex_);
    json view;
    try {
      // Named as check run in the folder names it (the server's folder is
      // its working directory), so that the messages read the same.
      view = LevelView(ShownPath(file, root_), at, unsaved_, root_);
    } catch (const DiagramError& e) {
      throw Refused(400, e.message());
    }
    json dirty = json::array();
    for (const auto& [path, text] : unsaved_) dirty.push_back(ShownPath(path, root_));
    view["unsaved"] = dirty;
    return view;
  }

  // An edit of the file `target_file` (as the page names it) by `change`
  // of its current text; then the level the page shows, checked again.
  template <class Change>
  json Apply(const json& body, const std::string& shown, Change change) {
    const std::string diagram = body.at("diagram").get<std::string>();
    Diagram(diagram);
    std::string file;
    try {
      file = Inside(shown);
    } catch (const Refused&) {
      throw Refused(403, shown +
                             ": outside the folder e2esim serve was started in, so not edited; "
                             "set the box's parameters on its instance instead");
    }
    file = Diagram(shown);  // only diagrams (.xml, regular files) are edited
    {
      std::lock_guard<std::mutex> lock(mutex_);
      const auto it = unsaved_.find(file);
      const std::string saved = ReadInputFile(file, {});
      const std::string text = it != unsaved_.end() ? it->second : saved;
      std::string edited;
      try {
        edited = change(text);
      } catch (const DiagramError& e) {
        throw Refused(400, e.what());
      }
      // Whatever the edit, it never leaves a file that is not XML.
      pugi::xml_document check;
      if (!check.load_buffer(edited.data(), edited.size()))
        throw Refused(400, ShownPath(file, root_) +
                               ": the edit would leave the file malformed XML; not made");
      if (edited == saved)
        unsaved_.erase(file);
      else
        unsaved_[file] = edited;
    }
    return Level(diagram, body.value("at", ""));
  }

  json SetParam(const json& body) {
    const json& t = body.at("target");
    const std::string shown = t.at("file").get<std::string>();
    const ParamTarget target{t.value("box", ""), t.value("block", ""),
                             t.at("param").get<std::string>()};
    const std::string value = body.at("value").get<std::string>();
    return Apply(body, shown, [&](const std::string& text) {
      return SetParamValue(text, shown, target, value);
    });
  }

  // An element of the level added or removed: {file, box, action:
  // add|remove, and the attributes}; the one removed is named by `key`
  // (a probe by its name, a connection by the input it drives).
  json Element(const json& body, const std::string& tag, const std::vector<std::string>& attributes,
               const std::string& key) {
    const std::string shown = body.at("file").get<std::string>();
    const std::string box = body.value("box", "");
    const std::string action = body.at("action").get<std::string>();
    if (action == "add") {
      std::string xml = "<" + tag;
      for (const std::string& a : attributes)
        xml += " " + a + "=\"" + XmlAttribute(body.at(a).get<std::string>()) + "\"";
      xml += "/>";
      return Apply(body, shown,
                   [&](const std::string& text) { return AddElement(text, shown, box, xml); });
    }
    if (action != "remove") throw Refused(400, "action: add or remove");
    const std::string value = body.at(key).get<std::string>();
    return Apply(body, shown, [&](const std::string& text) {
      return RemoveElement(text, shown, box, tag, key, value);
    });
  }

  // {file, box, name}: the block, its connections and its probes.
  json RemoveBlock(const json& body) {
    const std::string shown = body.at("file").get<std::string>();
    const std::string box = body.value("box", "");
    const std::string name = body.at("name").get<std::string>();
    return Apply(body, shown,
                 [&](const std::string& text) { return e2e::RemoveBlock(text, shown, box, name); });
  }

  // tf (a Bode plot), modes, or the ASD of the last run: e2esim's own
  // commands, their output as JSON.
  json Analysis(const json& body) {
    const std::string kind = body.at("kind").get<std::string>();
    if (kind == "asd") {
      std::string csv;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        if (!run_ || !run_->finished()) throw Refused(409, "no finished run to take the ASD of");
        csv = run_->csv();
      }
      return CsvJson(Capture(exe_, {"asd", csv, "-o", "-"}));
    }
    const std::string file = Diagram(body.at("diagram").get<std::string>());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!unsaved_.empty())
        throw Refused(409, "save the changes first: the analyses read the saved files");
    }
    if (kind == "modes") return json::parse(Capture(exe_, {"modes", file, "--json"}));
    if (kind != "tf") throw Refused(400, "kind: tf, modes or asd");
    std::vector<std::string> args{"tf",    file,
                                  "--in",  body.at("in").get<std::string>(),
                                  "--out", body.at("out").get<std::string>(),
                                  "-o",    "-"};
    for (const char* option : {"fmin", "fmax"})
      if (body.contains(option))
        args.insert(args.end(),
                    {std::string("--") + option, ExactText(body.at(option).get<double>())});
    return CsvJson(Capture(exe_, args));
  }

  // A result file under the folder (a run's CSV or HDF5 file), thinned to
  // about Run::kPoints rows.
  json Result(const std::string& name) const {
    const std::string path = Inside(name);
    const std::string ext = fs::path(path).extension().string();
    if (ext != ".csv" && ext != ".h5" && ext != ".hdf5")
      throw Refused(403, name + ": not a result (.csv, .h5)");
    if (!IsRegularFile(path)) throw Refused(404, name + ": no such file");
    Series s;
    try {
      s = ReadSeries(path, {});
    } catch (const DiagramError& e) {
      throw Refused(400, e.what());
    }
    json columns = json::array({"t"});
    for (const std::string& n : s.names) columns.push_back(n);
    const std::size_t n = s.columns.empty() ? 0 : s.columns[0].size();
    const std::size_t every = std::max<std::size_t>(1, (n + Run::kPoints - 1) / Run::kPoints);
    json rows = json::array();
    for (std::size_t i = 0; i < n; i += every) {
      json row = json::array({static_cast<double>(i) * s.dt});
      for (const auto& c : s.columns)
        row.push_back(std::isfinite(c[i]) ? json(c[i]) : json(nullptr));
      rows.push_back(row);
    }
    return {{"columns", columns}, {"data", rows}, {"samples", n}, {"dt", s.dt}};
  }

  json Save() {
    std::lock_guard<std::mutex> lock(mutex_);
    json saved = json::array();
    for (auto it = unsaved_.begin(); it != unsaved_.end(); it = unsaved_.erase(it)) {
      WriteReplacing(it->first, it->second);
      saved.push_back(ShownPath(it->first, root_));
    }
    return {{"saved", saved}};
  }

  // `text` as the new content of the diagram `path`: written beside it
  // with its mode, then renamed over it; on any failure the old file stays
  // and the temporary one is removed.
  void WriteReplacing(const std::string& path, const std::string& text) const {
    const std::string shown = ShownPath(path, root_);
    struct stat st {};
    if (::lstat(path.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
      throw Refused(409, shown + ": no longer a regular file; not saved");
    const std::string temp = path + ".e2esim-save";
    const int fd =
        ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0600);
    if (fd < 0) throw Refused(500, shown + ": cannot write beside it: " + std::strerror(errno));
    bool ok = ::fchmod(fd, st.st_mode & 07777) == 0;
    for (std::size_t done = 0; ok && done < text.size();) {
      const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
      if (n < 0 && errno == EINTR) continue;
      ok = n > 0;
      if (ok) done += static_cast<std::size_t>(n);
    }
    const int error = errno;
    ok = ::fsync(fd) == 0 && ok;
    ok = ::close(fd) == 0 && ok;
    if (!ok || std::rename(temp.c_str(), path.c_str()) != 0) {
      const int e = ok ? errno : error;
      ::unlink(temp.c_str());
      throw Refused(500, shown + ": cannot save (" + std::strerror(e) + "); the file is as it was");
    }
  }

  json Revert() {
    std::lock_guard<std::mutex> lock(mutex_);
    unsaved_.clear();
    return {{"reverted", true}};
  }

  json StartRun(const json& body) {
    const std::string file = Diagram(body.at("diagram").get<std::string>());
    const double duration = body.at("duration").get<double>();
    if (!(duration > 0) || !std::isfinite(duration))
      throw Refused(400, "the duration must be a positive number of seconds");
    std::lock_guard<std::mutex> lock(mutex_);
    if (!unsaved_.empty())
      throw Refused(409, "save the changes first: a run reads the saved files");
    run_.reset();
    run_ = std::make_unique<Run>(exe_, file, duration, temp_ + "/run.csv");
    return {{"started", true}};
  }

  json RunStatus(std::size_t since) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!run_) return {{"state", "none"}};
    return run_->Status(since);
  }

  void StopRun() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (run_) run_->Stop();
  }

  // The files under the folder whose names end in one of `extensions`.
  json Files(const std::vector<std::string>& extensions = {".xml"}) const {
    json files = json::array();
    std::error_code ec;
    fs::recursive_directory_iterator it(root_, fs::directory_options::skip_permission_denied, ec);
    for (; !ec && it != fs::recursive_directory_iterator(); it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (it->is_directory() &&
          (name.empty() || name[0] == '.' || name == "node_modules" || it.depth() >= 3)) {
        it.disable_recursion_pending();
        continue;
      }
      const std::string ext = it->path().extension().string();
      if (it->is_regular_file() &&
          std::find(extensions.begin(), extensions.end(), ext) != extensions.end()) {
        const std::string shown = ShownPath(it->path().string(), root_);
        if (shown.empty() || shown[0] == '/') continue;  // a link out of the folder
        files.push_back(shown);
        if (files.size() >= 1000) break;
      }
    }
    std::sort(files.begin(), files.end());
    return files;
  }

 private:
  const std::string root_, exe_;
  std::string temp_;  // the run's CSV, for its ASD
  std::mutex mutex_;
  std::map<std::string, std::string> unsaved_;  // canonical path → edited text
  std::unique_ptr<Run> run_;
};

}  // namespace

constexpr std::size_t kMaxBody = std::size_t{1} << 20;  // 1 MiB
constexpr std::size_t kWorkers = 64;

// Who may ask (docs/web.md, "Safe by default"): loopback; the Host the
// server listens as; no page of another origin (Origin, Sec-Fetch-Site);
// the token — for the API only in the header X-E2esim-Token, which no other
// page can set (a cookie is sent by the browser to every port of the host);
// a state change only as JSON; a body only with its length, within kMaxBody.
httplib::Server::HandlerResponse Admit(const httplib::Request& req, httplib::Response& res,
                                       int port, const std::string& token) {
  auto refuse = [&](int status, const std::string& why) {
    res.status = status;
    res.set_content(json{{"error", why}}.dump(), "application/json");
    return httplib::Server::HandlerResponse::Handled;
  };
  if (req.remote_addr != "127.0.0.1") return refuse(403, "only this machine may connect");
  const std::string self = "127.0.0.1:" + std::to_string(port);
  const std::string host = req.get_header_value("Host");
  if (host != self && host != "localhost:" + std::to_string(port))
    return refuse(403, "a request for another host than " + self);
  const std::string origin = req.get_header_value("Origin");
  const std::string site = req.get_header_value("Sec-Fetch-Site");
  const bool other_page = (req.has_header("Origin") && origin != "http://" + self &&
                           origin != "http://localhost:" + std::to_string(port)) ||
                          site == "cross-site" || site == "same-site";
  const bool api = req.path.rfind("/api/", 0) == 0;
  if (other_page && (api || req.method != "GET"))
    return refuse(
        403, "a request from another page (" + (origin.empty() ? site : origin) + "): refused");
  const bool query = req.has_param("token");
  // The header, which no other page can set without the server's consent;
  // for the page and its script also the address or the cookie.
  const bool header = req.has_header("X-E2esim-Token");
  const std::string given = header || api ? req.get_header_value("X-E2esim-Token")
                            : query       ? req.get_param_value("token")
                                          : CookieToken(req.get_header_value("Cookie"));
  if (!SameToken(given, token) || (other_page && !query && !header))
    return refuse(403, api ? "e2esim serve: the API takes its token in the header X-E2esim-Token"
                           : "e2esim serve: open the address it printed (with its token)");
  // A body refused is not read: the connection is closed after the answer.
  if (req.has_header("Transfer-Encoding")) {
    res.set_header("Connection", "close");
    return refuse(411, "a request body is sent with its Content-Length");
  }
  const std::string length = req.get_header_value("Content-Length");
  if (!length.empty() &&
      (length.size() > 9 || length.find_first_not_of("0123456789") != std::string::npos ||
       std::strtoul(length.c_str(), nullptr, 10) > kMaxBody)) {
    res.set_header("Connection", "close");
    return refuse(413, "a request body of at most 1 MiB");
  }
  if (req.method != "GET" && req.method != "HEAD") {
    const std::string type = req.get_header_value("Content-Type");
    if (type.substr(0, type.find(';')) != "application/json")
      return refuse(415, "a change is sent as application/json");
  }
  // The server compresses the page's files once itself (Asset::gzip); the
  // library would compress every answer again for each request (brotli:
  // seconds for the script). It decides by the request's Accept-Encoding,
  // so that is kept under another name for the files and hidden from it.
  auto& mutable_req = const_cast<httplib::Request&>(req);
  if (mutable_req.has_header("Accept-Encoding")) {
    mutable_req.headers.emplace("X-E2esim-Accept-Encoding",
                                mutable_req.get_header_value("Accept-Encoding"));
    mutable_req.headers.erase("Accept-Encoding");
  }
  // The page keeps the token as a cookie for its script and style.
  res.set_header("Set-Cookie", "e2esim_token=" + token + "; Path=/; HttpOnly; SameSite=Strict");
  if (api) res.set_header("Cache-Control", "no-store");  // the page's files say their own
  res.set_header("X-Content-Type-Options", "nosniff");
  res.set_header("X-Frame-Options", "DENY");
  res.set_header("Content-Security-Policy",
                 "default-src 'self'; img-src 'self' data:; style-src 'self' 'unsafe-inline'; "
                 "frame-ancestors 'none'");
  return httplib::Server::HandlerResponse::Unhandled;
}

namespace {

// Files are read only under the folder, the box library and the server's
// own temporary folder (a run's rows, for their ASD), by the server and by
// every command it starts (they inherit the variable).
void ConfineReads(const std::string& root, const Editor& editor) {
  std::error_code ec;
  std::string readable = root + ":" + fs::weakly_canonical(editor.temp(), ec).string();
  for (const std::string& dir : BoxPath()) {
    const std::string canonical = fs::weakly_canonical(dir, ec).string();
    if (!ec && canonical.find(':') == std::string::npos) readable += ":" + canonical;
  }
  setenv("E2ESIM_READ_ONLY_UNDER", readable.c_str(), 1);
}

void LimitConnections(httplib::Server& server) {
  server.set_payload_max_length(kMaxBody);
  // One request per connection: a body refused is then never read (the
  // connection closes after the answer, where keeping it alive would read
  // the body as the next request), and a connection holds a worker no
  // longer than its request; a client that sends nothing for two seconds
  // is dropped. A pool of kWorkers threads serves
  // the connections, so that a few dozen slow clients leave room for the page.
  server.set_keep_alive_timeout(1);
  server.set_keep_alive_max_count(1);
  server.set_read_timeout(2, 0);
  server.set_write_timeout(5, 0);
  server.new_task_queue = [] { return new httplib::ThreadPool(kWorkers); };
}

void RoutePage(httplib::Server& server) {
  // The page, its script and style: compressed once (Asset::gzip), the
  // script and style cached by the browser under their content's hash (the
  // page names them /app.js?v=HASH), the page itself never.
  FindAsset("app.js"), FindAsset("app.css"), FindAsset("index.html");  // made before serving
  static const auto send = [](const httplib::Request& req, httplib::Response& res, const Asset& a,
                              const std::string& text) {
    const bool gzip =
        req.get_header_value("X-E2esim-Accept-Encoding").find("gzip") != std::string::npos;
    res.set_header("Vary", "Accept-Encoding");
    if (gzip && !a.gzip.empty() && text.size() == a.content.size()) {
      res.set_header("Content-Encoding", "gzip");
      res.set_content(a.gzip.data(), a.gzip.size(), a.mime);
    } else {
      res.set_content(text, a.mime);
    }
  };
  server.Get("/", [](const httplib::Request& req, httplib::Response& res) {
    const Asset& page = *FindAsset("index.html");
    std::string text(page.content);
    for (const char* name : {"app.js", "app.css"}) {
      const std::string plain = std::string("\"/") + name + "\"";
      const auto at = text.find(plain);
      if (at != std::string::npos)
        text.replace(at, plain.size(),
                     std::string("\"/") + name + "?v=" + FindAsset(name)->hash + "\"");
    }
    res.set_header("Cache-Control", "no-store");
    send(req, res, page, text);
  });
  for (const char* name : {"app.js", "app.css"})
    server.Get(std::string("/") + name,
               [name](const httplib::Request& req, httplib::Response& res) {
                 const Asset& a = *FindAsset(name);
                 res.set_header("Cache-Control", req.get_param_value("v") == a.hash
                                                     ? "private, max-age=31536000, immutable"
                                                     : "no-cache");
                 res.set_header("ETag", "\"" + a.hash + "\"");
                 send(req, res, a, std::string(a.content));
               });
}

void RouteApi(httplib::Server& server, Editor& editor, const std::string& first,
              const std::string& root) {
  auto api = [](auto handler) {
    return [handler](const httplib::Request& req, httplib::Response& res) {
      // Bytes that are not UTF-8 (in a file's text, say) are replaced, so
      // that an answer is always JSON.
      const auto send = [&](int status, const json& j) {
        res.status = status;
        res.set_content(j.dump(-1, ' ', false, json::error_handler_t::replace), "application/json");
      };
      try {
        send(200, handler(req));
      } catch (const Refused& r) {
        send(r.status, {{"error", r.what()}});
      } catch (const DiagramError& e) {
        send(400, {{"error", e.what()}});
      } catch (const json::exception& e) {
        send(400, {{"error", std::string("a malformed request: ") + e.what()}});
      } catch (const std::exception& e) {
        send(500, {{"error", e.what()}});
      }
    };
  };
  server.Get("/api/start", api([&](const httplib::Request&) {
               return json{{"diagram", first}, {"root", root}};
             }));
  server.Get("/api/catalogue", api([](const httplib::Request&) { return CatalogueView(); }));
  server.Get("/api/files", api([&](const httplib::Request&) { return editor.Files(); }));
  server.Get("/api/level", api([&](const httplib::Request& req) {
               return editor.Level(req.get_param_value("file"), req.get_param_value("at"));
             }));
  server.Post("/api/param", api([&](const httplib::Request& req) {
                return editor.SetParam(json::parse(req.body));
              }));
  server.Get("/api/results", api([&](const httplib::Request&) {
               return editor.Files({".csv", ".h5", ".hdf5"});
             }));
  server.Get("/api/result", api([&](const httplib::Request& req) {
               return editor.Result(req.get_param_value("file"));
             }));
  server.Post("/api/probe", api([&](const httplib::Request& req) {
                return editor.Element(json::parse(req.body), "probe", {"name", "signal"}, "name");
              }));
  server.Post("/api/connect", api([&](const httplib::Request& req) {
                return editor.Element(json::parse(req.body), "connect", {"from", "to"}, "to");
              }));
  server.Post("/api/block", api([&](const httplib::Request& req) {
                const json body = json::parse(req.body);
                if (body.at("action").get<std::string>() != "remove")
                  return editor.Element(body, "block", {"name", "type"}, "name");
                return editor.RemoveBlock(body);
              }));
  server.Post("/api/analysis", api([&](const httplib::Request& req) {
                return editor.Analysis(json::parse(req.body));
              }));
  server.Post("/api/save", api([&](const httplib::Request&) { return editor.Save(); }));
  server.Post("/api/revert", api([&](const httplib::Request&) { return editor.Revert(); }));
  server.Post("/api/run", api([&](const httplib::Request& req) {
                return editor.StartRun(json::parse(req.body));
              }));
  server.Post("/api/stop", api([&](const httplib::Request&) {
                editor.StopRun();
                return json{{"stopped", true}};
              }));
  server.Get("/api/run", api([&](const httplib::Request& req) {
               const std::string since = req.get_param_value("since");
               char* end = nullptr;
               const unsigned long from = std::strtoul(since.c_str(), &end, 10);
               if (!since.empty() && (!end || *end != '\0'))
                 throw Refused(400, "since: a row number");
               return editor.RunStatus(from);
             }));
}

// Serves until SIGINT or SIGTERM: taken by a thread of its own (the
// server's threads, started after this, inherit the blocked mask).
void ServeUntilStopped(httplib::Server& server, int port, const std::string& token,
                       const std::string& root, const std::string& first) {
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &stop_signals, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  std::atomic<bool> ended{false};
  std::thread stopper([&] {
    int signo = 0;
    sigwait(&stop_signals, &signo);
    // A signal that comes before the server listens would be lost by
    // stop(): wait until it listens (or has ended).
    while (!server.is_running() && !ended)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    children.EndAll();  // a request waiting for a command ends with it
    server.stop();
  });
  std::printf("e2esim serve: %s\n  http://127.0.0.1:%d/?token=%s%s%s\n", root.c_str(), port,
              token.c_str(), first.empty() ? "" : "&file=", first.c_str());
  std::fflush(stdout);
  server.listen_after_bind();
  ended = true;
  // Ended otherwise than by a signal: wake the thread waiting for one.
  pthread_kill(stopper.native_handle(), SIGTERM);
  stopper.join();
}

}  // namespace

int ServeCommand(const ServeArgs& args) {
  std::error_code ec;
  const std::string root = fs::canonical(fs::current_path(), ec).string();
  if (ec) throw DiagramError({}, "cannot read the current folder");
  char exe[4096];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof exe - 1);
  if (n <= 0) throw RunError("cannot find the e2esim executable (/proc/self/exe)");
  exe[n] = '\0';
  Editor editor(root, exe);
  ConfineReads(root, editor);
  std::string first;
  if (!args.diagram.empty()) {
    try {
      first = ShownPath(editor.Diagram(args.diagram), root);
    } catch (const Refused& r) {
      throw DiagramError({}, r.what());
    }
  }
  if (args.port < 0 || args.port > 65535)
    throw DiagramError(AtSetting("port"), "a port is a number from 0 to 65535");

  const std::string token = RandomToken();
  httplib::Server server;
  LimitConnections(server);
  int port = 0;
  server.set_pre_routing_handler([&](const httplib::Request& req, httplib::Response& res) {
    return Admit(req, res, port, token);
  });
  server.set_exception_handler(
      [](const httplib::Request&, httplib::Response& res, std::exception_ptr) {
        res.status = 500;
        res.set_content(R"({"error":"e2esim serve: an internal error"})", "application/json");
      });
  RoutePage(server);
  RouteApi(server, editor, first, root);
  port = args.port == 0 ? server.bind_to_any_port("127.0.0.1")
                        : (server.bind_to_port("127.0.0.1", args.port) ? args.port : -1);
  if (port <= 0)
    throw RunError("cannot listen on 127.0.0.1:" + std::to_string(args.port) +
                   " (is another server there?)");
  ServeUntilStopped(server, port, token, root, first);
  return 0;
}

}  // namespace e2e
