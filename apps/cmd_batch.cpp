// `contacto batch SCENARIO... --out DIR [--jobs N] [solve options]`: solves many scenarios, each in
// its own `contacto solve` process (a crash, a bad file or an infeasible motion stays in its run),
// at most N at a time. Run i writes DIR/<scenario stem>/ (solve's own output folder, with its
// rules); the table is printed at the end and DIR/summary/ (an output folder too) receives
// summary.csv, summary.json and every run's stdout + stderr as <stem>.log. Every destination is
// validated before anything runs. Spreading the same runs over a cluster is the scheduler's job
// (docs/batch.md: Slurm job arrays, GNU parallel). Exit codes: 0 every run exited 0, 7 at least one
// did not (the table says which and why), 2 bad batch arguments or destinations (nothing was run).
#include <fcntl.h>
#include <stdlib.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "command.hpp"
#include "contacto/core/atomic_file.hpp"
#include "contacto/core/error.hpp"
#include "contacto/core/output_folder.hpp"
#include "output_folder_option.hpp"

extern char** environ;

namespace contacto::cli {
namespace {

namespace fs = std::filesystem;

constexpr int kExitSomeRunsFailed = 7;
constexpr const char* kSummaryFolder = "summary";

struct BatchOptions {
  std::vector<std::string> scenarios;
  std::string out, formulation;
  int jobs = 0;
  double mu = 0.0;
  bool no_figures = false, view = false, quiet = false;
};

struct Run {
  std::string name;
  fs::path scenario, out, log;
  pid_t pid = -1;
  int exit_code = -1;  ///< the process's exit code; 128 + signal when killed
  int signal = 0;
  double wall_s = 0.0, cpu_s = 0.0;
  std::chrono::steady_clock::time_point start;
  nlohmann::json report;  ///< DIR/<name>/report.json when the run wrote one
};

std::string meaning(const Run& r) {
  if (r.signal) return std::string("killed by signal ") + std::to_string(r.signal) + " (" + strsignal(r.signal) + ")";
  switch (r.exit_code) {
    case 0: return "solved";
    case 1: return "internal error";
    case 2: return "bad input";
    case 3: return "infeasible";
    case 4: return "iteration or time limit";
    case 5: return "solver failure";
    default: return "exit code " + std::to_string(r.exit_code);
  }
}

fs::path selfExecutable() {
  std::error_code ec;
  fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the contacto executable (/proc/self/exe): " + ec.message());
  return p;
}

void spawn(Run& r, const fs::path& exe, const BatchOptions& o) {
  std::vector<std::string> args = {exe.string(), "solve", r.scenario.string(), "--out", r.out.string(), "--quiet"};
  if (!o.formulation.empty()) args.insert(args.end(), {"--formulation", o.formulation});
  if (o.mu != 0.0) {
    std::ostringstream mu;
    mu.precision(17);
    mu << o.mu;
    args.insert(args.end(), {"--mu", mu.str()});
  }
  if (o.no_figures) args.push_back("--no-figures");
  if (o.view) args.push_back("--view");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, r.log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  r.start = std::chrono::steady_clock::now();
  const int rc = posix_spawn(&r.pid, exe.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) throw std::runtime_error("cannot start " + exe.string() + ": " + std::strerror(rc));
}

std::string fixed(double x, int digits) {
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", digits, x);
  return b;
}

std::string reportValue(const nlohmann::json& report, const std::string& a, const std::string& b = "") {
  const nlohmann::json* v = &report;
  for (const std::string& k : {a, b}) {
    if (k.empty()) break;
    if (!v->is_object() || !v->contains(k)) return "-";
    v = &v->at(k);
  }
  if (v->is_string()) return v->get<std::string>();
  if (v->is_boolean()) return v->get<bool>() ? "passed" : "FAILED";
  if (v->is_number_integer()) return std::to_string(v->get<long>());
  if (v->is_number()) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", v->get<double>());
    return buf;
  }
  return "-";
}

int runBatch(const BatchOptions& o) {
  if (o.scenarios.empty()) throw InputError("batch: expected at least one scenario");
  if (o.mu < 0.0 || std::isnan(o.mu)) throw InputError("--mu: expected a friction coefficient > 0, got " + std::to_string(o.mu));
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const fs::path dir = o.out;
  std::vector<Run> runs;
  std::map<std::string, std::string> by_name;
  for (const std::string& s : o.scenarios) {
    Run r;
    r.scenario = fs::absolute(s);
    r.name = fs::path(s).stem().string();
    if (r.name.empty() || r.name == kSummaryFolder || r.name.front() == '.')
      throw InputError(s + ": a scenario's file name gives its output folder; '" + r.name + "' cannot be one");
    if (auto [it, fresh] = by_name.emplace(r.name, s); !fresh)
      throw InputError(s + " and " + it->second + " would both write " + displayPath(dir / r.name) + " (rename one)");
    r.out = dir / r.name;
    runs.push_back(std::move(r));
  }
  // Every destination before any work: the runs' folders (as solve checks them) and the summary.
  std::vector<std::string> inputs;
  for (const Run& r : runs) {
    validateOutOption(r.out.string(), {r.scenario.string()});
    inputs.push_back(r.scenario.string());
  }
  const OutputFolderRules summary_rules = outputRules(inputs);
  validateOutputFolder(dir / kSummaryFolder, summary_rules);
  fs::create_directories(dir);
  // Logs are written while the runs go, in a private folder of ours; they end up in DIR/summary/.
  std::string pattern = (dir / ".contacto-batch-logs-XXXXXX").string();
  if (::mkdtemp(pattern.data()) == nullptr)
    throw InputError("--out " + displayPath(dir) + ": cannot create a folder there (" + std::strerror(errno) + ")");
  const fs::path logs = pattern;
  for (Run& r : runs) r.log = logs / (r.name + ".log");
  const fs::path exe = selfExecutable();

  std::size_t next = 0, finished = 0;
  std::map<pid_t, std::size_t> running;
  while (finished < runs.size()) {
    while (running.size() < static_cast<std::size_t>(jobs) && next < runs.size()) {
      spawn(runs[next], exe, o);
      running[runs[next].pid] = next;
      ++next;
    }
    int status = 0;
    rusage usage{};
    const pid_t pid = ::wait4(-1, &status, 0, &usage);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("wait4: ") + std::strerror(errno));
    }
    const auto it = running.find(pid);
    if (it == running.end()) continue;
    Run& r = runs[it->second];
    running.erase(it);
    ++finished;
    r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - r.start).count();
    r.cpu_s = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
              1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
    if (WIFEXITED(status)) {
      r.exit_code = WEXITSTATUS(status);
    } else if (WIFSIGNALED(status)) {
      r.signal = WTERMSIG(status);
      r.exit_code = 128 + r.signal;
    }
    // Only these exit codes come with a freshly written folder (a failed run leaves an old one untouched).
    const bool wrote_outputs = r.exit_code == 0 || (r.exit_code >= 3 && r.exit_code <= 5);
    if (wrote_outputs && fs::is_regular_file(r.out / "report.json")) {
      try {
        std::ifstream in(r.out / "report.json");
        r.report = nlohmann::json::parse(in);
      } catch (const std::exception&) {
        r.report = nullptr;  // a run that left a bad report is reported without its fields
      }
    }
    if (!o.quiet)
      std::fprintf(stderr, "contacto batch: [%zu/%zu] %s: exit %d (%s), %.2f s\n", finished, runs.size(), r.name.c_str(),
                   r.exit_code, meaning(r).c_str(), r.wall_s);
  }

  // The table, then DIR/summary/{summary.csv, summary.json, <stem>.log}.
  const std::vector<std::string> header = {"scenario", "exit", "meaning", "status", "wall [s]", "cpu [s]",
                                           "iterations", "min cone margin [N]", "dense check", "output"};
  const fs::path summary_dir = dir / kSummaryFolder;
  std::vector<std::vector<std::string>> rows;
  nlohmann::json summary = nlohmann::json::array();
  int failures = 0;
  for (const Run& r : runs) {
    failures += r.exit_code != 0;
    const bool wrote = r.report.is_object();
    const fs::path log = summary_dir / (r.name + ".log");
    rows.push_back({r.name, std::to_string(r.exit_code), meaning(r), wrote ? reportValue(r.report, "status") : "-",
                    fixed(r.wall_s, 2), fixed(r.cpu_s, 2), wrote ? reportValue(r.report, "iterations") : "-",
                    wrote ? reportValue(r.report, "dense_check", "min_cone_margin") : "-",
                    wrote ? reportValue(r.report, "dense_check", "passed") : "-",
                    wrote ? r.out.string() : "(none; see " + log.string() + ")"});
    summary.push_back({{"scenario", r.scenario.string()}, {"name", r.name}, {"exit_code", r.exit_code},
                       {"meaning", meaning(r)}, {"signal", r.signal}, {"wall_s", r.wall_s}, {"cpu_s", r.cpu_s},
                       {"output", wrote ? r.out.string() : ""}, {"log", log.string()},
                       {"status", wrote ? r.report.value("status", "") : ""}});
  }
  std::vector<std::size_t> width(header.size());
  for (std::size_t c = 0; c < header.size(); ++c) {
    width[c] = header[c].size();
    for (const auto& row : rows) width[c] = std::max(width[c], row[c].size());
  }
  auto printRow = [&](const std::vector<std::string>& row) {
    for (std::size_t c = 0; c < row.size(); ++c)
      std::printf("%s%-*s", c ? "  " : "", c + 1 < row.size() ? static_cast<int>(width[c]) : 0, row[c].c_str());
    std::printf("\n");
  };
  printRow(header);
  for (const auto& row : rows) printRow(row);

  auto csvField = [](const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
  };
  writeDirectoryAtomically(summary_dir, summary_rules, [&](const fs::path& fresh) {
    writeFileAtomically(fresh / "summary.csv", [&](std::ostream& out) {
      out << "scenario,exit,meaning,status,wall_s,cpu_s,iterations,min_cone_margin,dense_check,output\n";
      for (const auto& row : rows) {
        for (std::size_t c = 0; c < row.size(); ++c) out << (c ? "," : "") << csvField(row[c]);
        out << "\n";
      }
    });
    writeFileAtomically(fresh / "summary.json", [&](std::ostream& out) { out << summary.dump(2) << "\n"; });
    for (const Run& r : runs)
      if (fs::is_regular_file(r.log)) fs::copy_file(r.log, fresh / (r.name + ".log"));
  });
  // Our private log folder: only the files we made there, then the folder.
  std::error_code ec;
  for (const Run& r : runs) fs::remove(r.log, ec);
  fs::remove(logs, ec);
  std::printf("%zu runs, %d failed, %d jobs; summary and logs: %s/\n", runs.size(), failures, jobs,
              summary_dir.string().c_str());
  return failures == 0 ? kExitSolved : kExitSomeRunsFailed;
}

const CommandRegistrar registrar{Command{
    "batch", "Solve many scenarios, one `contacto solve` process each, N at a time, with a summary table",
    [](CLI::App& sub) -> std::function<int()> {
      auto o = std::make_shared<BatchOptions>();
      sub.add_option("scenarios", o->scenarios, "Scenario files (YAML); each writes DIR/<file stem>/")->required();
      sub.add_option("--out,-o", o->out, "Folder of the runs: DIR/<scenario stem>/ each, DIR/summary/ (table and logs)")->required();
      sub.add_option("--jobs,-j", o->jobs, "Processes at a time (default: the number of CPUs)")
          ->check(CLI::Range(1, 1024));
      sub.add_option("--formulation", o->formulation, "Passed to every solve");
      sub.add_option("--mu", o->mu, "Passed to every solve (> 0)");
      sub.add_flag("--no-figures", o->no_figures, "Passed to every solve");
      sub.add_flag("--view", o->view, "Passed to every solve (view.html in each run folder)");
      sub.add_flag("--quiet,-q", o->quiet, "No progress line per finished run on stderr");
      return [o] { return runBatch(*o); };
    }}};

}  // namespace
}  // namespace contacto::cli
