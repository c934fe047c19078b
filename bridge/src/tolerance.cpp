#include "spacs/bridge/tolerance.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace spacs::bridge {

bool Tolerance::admits(const offsets::OffsetEntry& entry, double recorded, double replayed) const noexcept {
  const double delta = std::abs(recorded - replayed);
  if (!(delta == delta)) return false;  // NaN against a number
  if (delta <= absolute_si) return true;
  const double magnitude = std::max(std::abs(recorded), std::abs(replayed));
  if (relative > 0.0 && delta <= relative * magnitude) return true;
  if (raw_counts > 0.0) {
    double lsb = std::abs(entry.si_per_raw);
    if (entry.type == offsets::RawType::kF64) lsb *= magnitude * std::ldexp(1.0, -52);
    if (entry.type == offsets::RawType::kF32) lsb *= magnitude * std::ldexp(1.0, -23);
    if (delta <= raw_counts * lsb) return true;
  }
  return false;
}

std::string Tolerance::describe() const {
  std::string out;
  char text[40];
  auto add = [&](double v, const char* suffix) {
    std::snprintf(text, sizeof text, "%g", v);
    out += (out.empty() ? "" : " or ") + std::string(text) + suffix;
  };
  if (absolute_si > 0.0) add(absolute_si, "");
  if (relative > 0.0) add(relative, " rel");
  if (raw_counts > 0.0) add(raw_counts, " lsb");
  return out.empty() ? "0" : out;
}

void ToleranceSet::set(std::string_view name, const Tolerance& tolerance) {
  if (name == "*") {
    fallback_ = tolerance;
    return;
  }
  const offsets::OffsetEntry* e = offsets::find(name);
  if (e == nullptr || !e->is_numeric()) {
    throw std::invalid_argument("'" + std::string(name) + "' is not a numeric catalog offset (spacs offsets list)");
  }
  by_address_[e->address] = tolerance;
}

const Tolerance& ToleranceSet::for_entry(const offsets::OffsetEntry& entry) const noexcept {
  const auto it = by_address_.find(entry.address);
  return it != by_address_.end() ? it->second : fallback_;
}

ToleranceSet ToleranceSet::parse(const std::vector<std::string>& specs) {
  // Collect per name first, so NAME=ABS and NAME=REL% combine.
  std::map<std::string, Tolerance> by_name;
  for (const std::string& spec : specs) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument("bad tolerance '" + spec +
                                  "': expected NAME=VALUE, NAME=VALUE% or NAME=Nlsb (NAME a catalog offset or *)");
    }
    const std::string name = spec.substr(0, eq);
    std::string value = spec.substr(eq + 1);
    const bool percent = !value.empty() && value.back() == '%';
    if (percent) value.pop_back();
    const bool lsb = value.size() > 3 && value.compare(value.size() - 3, 3, "lsb") == 0;
    if (lsb) value.resize(value.size() - 3);
    double v = 0.0;
    std::size_t used = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !(v >= 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("bad tolerance '" + spec + "': the value must be a non-negative number");
    }
    Tolerance& t = by_name[name];
    if (percent) {
      t.relative = v / 100.0;
    } else if (lsb) {
      t.raw_counts = v;
    } else {
      t.absolute_si = v;
    }
  }
  ToleranceSet set;
  for (const auto& [name, t] : by_name) {
    try {
      set.set(name, t);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument("bad tolerance for " + std::string(e.what()));
    }
  }
  return set;
}

}  // namespace spacs::bridge
