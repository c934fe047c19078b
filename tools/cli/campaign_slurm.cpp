#include "campaign_slurm.hpp"

#include <algorithm>
#include <sstream>

namespace spacs::tools {

namespace {
// Single quotes for the shell: the folder may hold spaces.
std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
}  // namespace

std::vector<Slice> slices(int runs, int tasks) {
  std::vector<Slice> out;
  if (runs <= 0) return out;
  tasks = std::clamp(tasks, 1, runs);
  const int base = runs / tasks, extra = runs % tasks;
  int first = 0;
  for (int t = 0; t < tasks; ++t) {
    const int count = base + (t < extra ? 1 : 0);
    out.push_back({first, count});
    first += count;
  }
  return out;
}

std::string array_script(const SlurmJob& job) {
  const std::vector<Slice> s = slices(job.runs, job.tasks);
  std::ostringstream o;
  o << "#!/bin/bash\n"
    << "# spacs campaign " << job.name << ": " << job.runs << " runs in " << s.size()
    << " array tasks; task k flies runs first[k] .. first[k] + count[k] - 1.\n"
    << "# Completed runs are skipped, so resubmitting finishes an interrupted campaign.\n"
    << "#SBATCH --job-name=" << job.name << "\n"
    << "#SBATCH --array=0-" << s.size() - 1 << "\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << (job.dir / "slurm" / "task-%A_%a.log").string() << "\n"
    << "set -euo pipefail\n"
    << "first=(";
  for (std::size_t i = 0; i < s.size(); ++i) o << (i ? " " : "") << s[i].first;
  o << ")\ncount=(";
  for (std::size_t i = 0; i < s.size(); ++i) o << (i ? " " : "") << s[i].count;
  o << ")\n"
    << "task=${SLURM_ARRAY_TASK_ID:?run this script with sbatch (a job array)}\n"
    << "exec " << quoted(job.spacs.string()) << " campaign-worker " << quoted(job.dir.string())
    << " --first \"${first[$task]}\" --count \"${count[$task]}\"\n";
  return o.str();
}

std::string gather_script(const SlurmJob& job) {
  std::ostringstream o;
  o << "#!/bin/bash\n"
    << "# spacs campaign " << job.name << ": the summary of every run, after the whole array.\n"
    << "#SBATCH --job-name=" << job.name << "-gather\n"
    << "#SBATCH --cpus-per-task=1\n"
    << "#SBATCH --output=" << (job.dir / "slurm" / "gather-%j.log").string() << "\n"
    << "exec " << quoted(job.spacs.string()) << " campaign --gather " << quoted(job.dir.string()) << "\n";
  return o.str();
}

}  // namespace spacs::tools
