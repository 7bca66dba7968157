#pragma once
// Mesh quality statistics as pictures (17.3.15, Figure 17.16): one panel per indicator of a
// QualityReport, its histogram as the percentage of values in each bin, the band counted as
// good shaded and the optimal value marked by a vertical line. PNG, SVG or PDF by extension.
#include <aftmesh/remesh/quality.hpp>

#include <string>

namespace aftmesh::cli {

// Throws InputError when `path` has an extension that cannot be drawn (checked before the work).
void check_histogram_path(const std::string& path);

// Throws InputError for an unknown extension, WorkError when the file cannot be written. The
// file is written through an AtomicFile.
void plot_histograms(const QualityReport& report, const std::string& path,
                     const std::string& title);

}  // namespace aftmesh::cli
