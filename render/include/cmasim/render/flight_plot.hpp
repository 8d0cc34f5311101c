#pragma once
// flight.png: three stacked charts over simulated time, one line per drone in its community's
// colour: speed (each community's vmax dashed in its colour), |a|, and the distance from the
// drone's bounding sphere to the nearest obstacle surface (0 dashed: contact; below: overlap),
// with a tick across the drone's line at every contact it started, coloured by kind. Every axis
// is scaled to the data. The data is a FlightTrace (filled by recording/'s
// FlightSeries); this file only draws it, into a raster (no GL).
#include <string>

#include "cmasim/render/image.hpp"
#include "cmasim/spec/flight_trace.hpp"
#include "cmasim/spec/world_spec.hpp"

namespace cmasim::render {

RgbaImage draw_flight_plot(const WorldSpec& spec, const FlightTrace& trace, int width = 1000,
                           int height = 900);
// draw_flight_plot + write_png (through a temporary file and a rename). Throws RenderError.
void write_flight_plot(const std::string& path, const WorldSpec& spec, const FlightTrace& trace,
                       int width = 1000, int height = 900);

}  // namespace cmasim::render
