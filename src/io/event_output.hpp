#pragma once
// The files of the microseismic event catalogue (observe/events.hpp):
//   events.csv               id,time,x,y,z,breaks,m0,mw,iso,dc,clvd,mode,energy,me
//   events.pvd + vtk/events.vtp   the events as points (time, m0, mw, ...)
//   summary.json             events: {count, b_value, mc, mw_max, ...} and
//                            damage: {orientation_histogram, ...}
#include <string>

#include <nlohmann/json.hpp>

#include "sim/runner.hpp"

namespace hfdem {

// Writes events.csv and the .pvd/.vtp pair into dir and adds the `events`
// and `damage` blocks to the summary j.
void write_event_outputs(const std::string& dir, const EventCatalogue& events, const Simulation& sim,
                         const CaseConfig& c, nlohmann::json& j);

}  // namespace hfdem
