#include "sim/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace hfdem {

namespace {
std::vector<SeriesColumn> base_columns() {
  return {{"step", dim::none},
          {"time", dim::time},
          {"kinetic_energy", {2, 1, -2}},
          {"bonds_intact", dim::none},
          {"bonds_broken_tension", dim::none},
          {"bonds_broken_shear", dim::none},
          {"contacts_active", dim::none}};
}

void base_row(const Simulation& s, std::vector<double>& row) {
  std::size_t t = 0, sh = 0;
  for (auto st : s.bonds.status) {
    t += st == BondStatus::broken_tension;
    sh += st == BondStatus::broken_shear;
  }
  row = {static_cast<double>(s.step_count), s.time, s.particles.kinetic_energy(),
         static_cast<double>(s.bonds.size() - t - sh), static_cast<double>(t), static_cast<double>(sh),
         static_cast<double>(s.contacts.active())};
}
}  // namespace

RunControl plan_run(const CaseConfig& c, const Simulation& sim) {
  RunControl rc;
  const double dt = sim.integrator.dt;
  if (c.time.steps > 0) rc.max_steps = c.time.steps;
  else if (c.time.end_time > 0) rc.max_steps = static_cast<std::int64_t>(std::ceil(c.time.end_time / dt - 1e-9));
  else {
    // A loading test stops itself; bound it by the strain limit.
    const Wall* top = sim.walls.find(1, +1);
    const Wall* bot = sim.walls.find(1, -1);
    double h = (top && bot) ? top->position - bot->position : 1;
    double v = (top ? std::abs(top->velocity) : 0) + (bot ? std::abs(bot->velocity) : 0);
    rc.max_steps = v > 0 ? static_cast<std::int64_t>(1.2 * c.test.max_strain * h / (v * dt)) + 1000 : 10000;
  }
  rc.interval = c.output.interval > 0 ? c.output.interval : std::max<std::int64_t>(1, rc.max_steps / 200);
  return rc;
}

std::int64_t checkpoint_interval(const CaseConfig& c, const RunControl& rc) {
  if (!c.checkpoint.enabled) return 0;
  if (c.checkpoint.interval > 0) return c.checkpoint.interval;
  return std::max<std::int64_t>(1, rc.max_steps / 10);
}

RunSummary run_case(const CaseConfig& c, Simulation& sim, RunObserver& obs, const RunOptions& opt) {
  RunSummary out;
  RunProgress prog;
  prog.plan = plan_run(c, sim);
  const RunControl& rc = prog.plan;
  std::unique_ptr<LoadingTest> test;
  if (c.test.type != "none") test = std::make_unique<LoadingTest>(c.test, sim);
  out.columns = base_columns();
  if (test)
    for (const char* n : {"axial_strain", "lateral_strain"}) out.columns.push_back({n, dim::none});
  if (test) {
    out.columns.push_back({"axial_stress", dim::stress});
    out.columns.push_back({"platen_force", dim::force});
  }
  obs.extra_columns(out.columns);
  prog.energy.start(sim);
  // A restart overwrites the state (and the progress) made from the built case.
  const bool restarted = opt.checkpoints && opt.checkpoints->restore(sim, test.get(), prog);
  prog.energy.prepare(sim);
  const std::int64_t every = opt.checkpoints ? checkpoint_interval(c, rc) : 0;
  std::int64_t saved_at = restarted ? sim.step_count : -1;
  obs.begin(sim, out.columns);
  auto t0 = std::chrono::steady_clock::now();
  std::vector<double> row;
  auto make_row = [&] {
    base_row(sim, row);
    if (test) {
      const auto& q = test->last();
      row.insert(row.end(), {q.axial_strain, q.lateral_strain, q.axial_stress, q.force});
    }
    obs.extra_values(sim, row);
  };
  make_row();
  if (!restarted) {
    obs.sample(sim, row);
    obs.snapshot(sim);
  }
  bool done = false;
  out.stop_reason = "reached the end of the run";
  while (!done && sim.step_count < rc.max_steps) {
    if (opt.stop && *opt.stop) {
      out.interrupted = true;
      break;
    }
    sim.step();
    if (c.time.energy_check) prog.energy.after_step(sim);
    if (test && test->after_step(sim)) {
      done = true;
      out.stop_reason = test->stop_reason();
    }
    const bool last = done || sim.step_count == rc.max_steps;
    if (sim.step_count % rc.interval == 0 || last) {
      make_row();
      obs.sample(sim, row);
      if (++prog.samples % rc.snapshot_every == 0 && !last) obs.snapshot(sim);
      obs.progress(sim, static_cast<double>(sim.step_count) / static_cast<double>(rc.max_steps));
    }
    if (every > 0 && !last && sim.step_count % every == 0) {
      opt.checkpoints->save(sim, test.get(), prog);
      saved_at = sim.step_count;
    }
    if (opt.kill_at_step > 0 && sim.step_count == opt.kill_at_step) std::raise(opt.kill_signal);
  }
  if (out.interrupted) {
    // The state at a step boundary: a checkpoint to continue from, no extra
    // series row or snapshot (a restart then gives the uninterrupted outputs).
    out.stop_reason = "interrupted";
    if (opt.checkpoints && saved_at != sim.step_count) opt.checkpoints->save(sim, test.get(), prog);
    make_row();
  } else {
    if (!done && test && sim.step_count >= rc.max_steps) out.stop_reason = "reached the step limit before the test ended";
    obs.snapshot(sim);
  }
  out.steps = sim.step_count;
  out.time = sim.time;
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  out.final_row = row;
  if (test) {
    out.results = test->results();
    out.curve = test->curve();
  }
  return out;
}

}  // namespace hfdem
