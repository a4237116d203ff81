// The watcher's one-line view of a run's latest measures (swarm_watch). Pure.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace swarm::monitor {

/// One metrics row as text: `columns` and `values` as a MeasuresSample and
/// its RunInfo carry them (values in column order, NaN for none), `steps` the
/// run's length. The base measures first (step and share done, alive robots,
/// components, coherence, connectivities, area, axial ratio, forward share),
/// then the optional ones present (progress, distances to the centroid, mean
/// minimum distances, insiders and outsiders), without their standard
/// deviations and baselines. Cut to `width` characters when width > 0.
std::string watch_line(const std::vector<std::string>& columns, const std::vector<double>& values, std::int64_t steps,
                       std::size_t width);

}  // namespace swarm::monitor
