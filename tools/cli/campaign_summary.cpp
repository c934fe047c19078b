#include "campaign_summary.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <stdexcept>

#include "campaign_spec.hpp"

namespace spacs::tools {

namespace {
using nlohmann::json;
namespace fs = std::filesystem;

json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return json();
  json j = json::parse(in, nullptr, false);
  return j.is_discarded() ? json() : j;
}
}  // namespace

std::array<double, 2> wilson_interval(long k, long n, double z) {
  if (n <= 0) return {0.0, 1.0};
  if (k < 0 || k > n) throw std::invalid_argument("wilson_interval: need 0 <= k <= n");
  const double nn = static_cast<double>(n);
  const double p = static_cast<double>(k) / nn;
  const double z2 = z * z;
  const double centre = (p + z2 / (2.0 * nn)) / (1.0 + z2 / nn);
  const double half = z / (1.0 + z2 / nn) * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn));
  // At k = 0 (k = n) the lower (upper) bound is 0 (1) exactly; the formula
  // only reaches it up to rounding.
  return {k == 0 ? 0.0 : std::max(0.0, centre - half), k == n ? 1.0 : std::min(1.0, centre + half)};
}

double quantile(std::vector<double> values, double p) {
  if (values.empty()) throw std::invalid_argument("quantile of no values");
  std::sort(values.begin(), values.end());
  const double pos = p * static_cast<double>(values.size() - 1);
  const auto i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= values.size()) return values.back();
  return values[i] + (pos - static_cast<double>(i)) * (values[i + 1] - values[i]);
}

double bounds_margin(const json& m) {
  constexpr double kNone = -std::numeric_limits<double>::infinity();
  if (!m.is_object() || m.value("diverged", true)) return kNone;
  double margin = std::numeric_limits<double>::infinity();
  if (!m.contains("bounds") || !m["bounds"].is_object()) return margin;
  for (const auto& [name, b] : m["bounds"].items()) {
    if (!b.contains("value") || !b["value"].is_number()) {
      if (!b.value("passed", false)) return kNone;
      continue;
    }
    const double v = b["value"].get<double>();
    const std::string kind = b.value("kind", "");
    const json& limit = b["limit"];
    double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
    if (kind == "range" && limit.is_array() && limit.size() == 2) {
      lo = limit[0].get<double>();
      hi = limit[1].get<double>();
    } else if (kind == "max" && limit.is_number()) {
      hi = limit.get<double>();
    } else if (kind == "min" && limit.is_number()) {
      lo = limit.get<double>();
    }
    // Relative to the limit's size (1e-9 for a zero limit), so bounds in different units compare.
    if (std::isfinite(hi)) margin = std::min(margin, (hi - v) / std::max(std::fabs(hi), 1e-9));
    if (std::isfinite(lo)) margin = std::min(margin, (v - lo) / std::max(std::fabs(lo), 1e-9));
  }
  return margin;
}

json summarize(const fs::path& dir, const json& campaign, int requested, int worst_count) {
  struct Row {
    int index;
    json result, metrics;
    double margin;
  };
  std::vector<Row> rows;
  std::vector<int> missing;
  std::map<std::string, int> outcomes;
  std::map<std::string, std::vector<double>> values;  // metric -> values over the runs that have it
  long passed = 0;
  double run_time_s = 0.0;
  for (int i = 0; i < requested; ++i) {
    const fs::path run = dir / "runs" / run_folder_name(i);
    json result = read_json(run / "result.json");
    if (!result.is_object() || !result.contains("passed")) {
      missing.push_back(i);
      continue;
    }
    json metrics = read_json(run / "metrics.json");
    // The verdict is the run's own metrics.json `passed` (its bounds are the
    // campaign's envelopes) and a flight that ended normally.
    const bool ok = result.value("outcome", "") == "completed" && metrics.is_object() &&
                    metrics.value("passed", false) && !metrics.value("diverged", true);
    passed += ok ? 1 : 0;
    outcomes[result.value("outcome", "unknown")] += 1;
    run_time_s += result.value("wall_s", 0.0);
    if (metrics.is_object()) {
      for (const auto& [key, v] : metrics.items()) {
        if (key != "seed" && v.is_number()) values[key].push_back(v.get<double>());
      }
    }
    const double margin = ok || metrics.is_object() ? bounds_margin(metrics) : -std::numeric_limits<double>::infinity();
    result["passed"] = ok;
    rows.push_back({i, std::move(result), std::move(metrics), margin});
  }
  const long n = static_cast<long>(rows.size());
  const auto ci = wilson_interval(passed, n);
  json s;
  s["campaign"] = campaign.value("name", "");
  s["campaign_file"] = campaign.value("campaign_file", "");
  s["base"] = campaign.value("base", "");
  s["master_seed"] = campaign.value("seed", std::uint64_t{0});
  s["requested_runs"] = requested;
  s["runs"] = n;
  s["passed"] = passed;
  s["failed"] = n - passed;
  s["pass_rate"] = n > 0 ? json(static_cast<double>(passed) / static_cast<double>(n)) : json(nullptr);
  s["pass_rate_ci95"] = {ci[0], ci[1]};
  s["missing_runs"] = missing.size();  // before the list below is cut
  // The first 100 missing indices: enough to see a pattern, short enough to read.
  if (missing.size() > 100) missing.resize(100);
  s["missing"] = missing;
  s["outcomes"] = outcomes;
  s["run_time_s"] = run_time_s;
  s["envelopes"] = campaign.value("envelopes", json());
  json stats = json::object();
  for (const auto& [key, v] : values) {
    double sum = 0.0, sum2 = 0.0;
    for (double x : v) sum += x;
    const double mean = sum / static_cast<double>(v.size());
    for (double x : v) sum2 += (x - mean) * (x - mean);
    stats[key] = {{"count", v.size()},
                  {"mean", mean},
                  {"std", v.size() > 1 ? std::sqrt(sum2 / static_cast<double>(v.size() - 1)) : 0.0},
                  {"min", quantile(v, 0.0)},
                  {"p05", quantile(v, 0.05)},
                  {"p50", quantile(v, 0.5)},
                  {"p95", quantile(v, 0.95)},
                  {"max", quantile(v, 1.0)}};
  }
  s["metrics"] = stats;
  // Worst first: missed runs by how far they missed, then the narrowest passes.
  std::stable_sort(rows.begin(), rows.end(), [](const Row& a, const Row& b) { return a.margin < b.margin; });
  json worst = json::array();
  for (std::size_t k = 0; k < rows.size() && static_cast<int>(k) < worst_count; ++k) {
    const Row& r = rows[k];
    const fs::path folder = dir / "runs" / run_folder_name(r.index);
    json missed = json::array();
    if (r.metrics.is_object() && r.metrics.contains("bounds")) {
      for (const auto& [name, b] : r.metrics["bounds"].items()) {
        if (!b.value("passed", false)) missed.push_back(name);
      }
    }
    worst.push_back({{"index", r.index},
                     {"seed", r.result.value("seed", std::uint64_t{0})},
                     {"passed", r.result["passed"]},
                     {"outcome", r.result.value("outcome", "")},
                     {"error", r.result.value("error", "")},
                     {"margin", std::isfinite(r.margin) ? json(r.margin) : json(nullptr)},
                     {"missed_bounds", missed},
                     {"folder", folder.string()},
                     {"rerun", "tools/spacs run " + (folder / "scenario.json").string() + " --in-process --out " +
                                   (folder / "rerun").string()}});
  }
  s["worst_runs"] = worst;
  return s;
}

}  // namespace spacs::tools
