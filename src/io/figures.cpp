#include "contacto/io/figures.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace contacto::io {

namespace fs = std::filesystem;

fs::path figurePython() {
  if (const char* p = std::getenv("CONTACTO_PYTHON"); p && *p) return p;
  return "/usr/bin/python3";
}

namespace {
std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

FigureResult makeFigures(const fs::path& script, const fs::path& dir, const fs::path& log,
                         const std::vector<std::string>& expected) {
  FigureResult r;
  const fs::path python = figurePython();
  if (!fs::exists(python)) {
    r.note = python.string() + " not found: figures skipped (install python3 and python3-matplotlib)";
    return r;
  }
  if (!fs::is_regular_file(script)) {
    r.note = "plot script " + script.string() + " not found: figures skipped";
    return r;
  }
  const fs::path capture = log.empty() ? dir / ".plot.log" : log;
  const std::string cmd = shellQuote(python.string()) + " " + shellQuote(script.string()) + " " +
                          shellQuote(dir.string()) + " > " + shellQuote(capture.string()) + " 2>&1";
  const int raw = std::system(cmd.c_str());
  const int rc = raw == -1 ? -1 : (WIFEXITED(raw) ? WEXITSTATUS(raw) : -1);
  std::string output;
  {
    std::ifstream in(capture);
    std::ostringstream s;
    s << in.rdbuf();
    output = s.str();
  }
  if (log.empty()) {
    std::error_code ec;
    fs::remove(capture, ec);
  }
  while (!output.empty() && (output.back() == '\n' || output.back() == '\r')) output.pop_back();
  if (rc == 3) {
    r.note = "matplotlib is not available for " + python.string() + ": figures skipped (" + output + ")";
    return r;
  }
  if (rc != 0) {
    r.note = "plot script failed (exit " + std::to_string(rc) + "): " + output;
    return r;
  }
  for (const std::string& f : expected)
    if (fs::is_regular_file(dir / f)) r.files.emplace_back(f);
  r.made = r.files.size() == expected.size();
  if (!r.made) r.note = "plot script exited 0 but did not write every figure";
  return r;
}

}  // namespace contacto::io
