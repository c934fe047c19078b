#include "run_support.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

namespace spacs::tools {

namespace fs = std::filesystem;

void add_run_options(CLI::App& app, RunOptions& options, bool scenario_required) {
  auto* scenario = app.add_option("SCENARIO", options.scenario, "scenario name (controller/scenarios/NAME.json) or file");
  if (scenario_required) scenario->required();
  app.add_flag("--lockstep", options.lockstep, "plant and controller advance frame by frame (reproducible)");
  app.add_option("--speed", options.speed, "lockstep pacing: N times real time (default: as fast as possible)")
      ->check(CLI::PositiveNumber);
  app.add_flag("--in-process", options.in_process, "fly plant and controller in this process (local transport, lockstep)");
  app.add_option("--strategy", options.strategy,
                 "symmetric-adaptive, asymmetric-adaptive, practical-adaptive, ndi, pid (default: the scenario's)");
  app.add_option("--seed", options.seed, "random seed (default: the scenario's)");
  app.add_option("--out", options.out, "run folder (default: a new folder under runs/)");
}

fs::path make_run_folder(const std::string& out, const std::string& scenario) {
  fs::path dir;
  if (!out.empty()) {
    dir = out;
    if (fs::exists(dir / "offsets.sol")) {
      throw std::runtime_error("--out " + out + " already holds a run (offsets.sol); choose an empty folder");
    }
  } else {
    const std::time_t now = std::time(nullptr);
    std::tm tm{};
    localtime_r(&now, &tm);
    char stamp[32];
    std::strftime(stamp, sizeof stamp, "%Y%m%d-%H%M%S", &tm);
    dir = fs::path("runs") / (scenario + "-" + stamp);
    for (int n = 2; fs::exists(dir); ++n) dir = fs::path("runs") / (scenario + "-" + stamp + "-" + std::to_string(n));
  }
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw std::runtime_error("cannot create run folder " + dir.string() + ": " + ec.message());
  return fs::absolute(dir);
}

namespace {
nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in, nullptr, false);
}
}  // namespace

void print_bounds(const fs::path& metrics_json) {
  const nlohmann::json m = read_json(metrics_json);
  if (m.is_discarded()) {
    spdlog::error("{} is not valid JSON", metrics_json.string());
    return;
  }
  std::fprintf(stderr, "\n%-28s %14s %12s  %s\n", "bound", "value", "limit", "");
  if (m.contains("bounds") && m["bounds"].is_object()) {
    for (const auto& [name, b] : m["bounds"].items()) {
      const bool passed = b.value("passed", false);
      std::fprintf(stderr, "%-28s %14.4f %12.4f  %s\n", name.c_str(), b.value("value", 0.0), b.value("limit", 0.0),
                   passed ? "ok" : "MISSED");
    }
  }
  std::fprintf(stderr, "%-28s %14s\n", "diverged", m.value("diverged", false) ? "yes" : "no");
  std::fprintf(stderr, "%-28s %14s\n\n", "bounds", m.value("passed", false) ? "met" : "NOT met");
}

bool metrics_passed(const fs::path& metrics_json) {
  const nlohmann::json m = read_json(metrics_json);
  return !m.is_discarded() && m.value("passed", false) && !m.value("diverged", true);
}

void make_report(const fs::path& run_dir) {
  const fs::path script = fs::path(SPACS_SOURCE_DIR) / "tools" / "report" / "make_report.py";
  if (!fs::exists(script)) return;
  const std::string command = "/usr/bin/python3 '" + script.string() + "' '" + run_dir.string() + "' >> '" +
                              (run_dir / "report.log").string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    spdlog::warn("report.html could not be made: see {}", (run_dir / "report.log").string());
  } else {
    spdlog::info("report: {}", (run_dir / "report.html").string());
  }
}

std::string last_error_line(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last, any;
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    any = line;
    if (line.find("error") != std::string::npos || line.find("FAIL") != std::string::npos) last = line;
  }
  const std::string& pick = last.empty() ? any : last;
  return pick.empty() ? "(its log " + log.string() + " is empty)" : pick;
}

}  // namespace spacs::tools
