// The rate-distortion curve as a PNG, drawn by gnuplot (Debian package gnuplot-nox, installed by
// scripts/setup): Hausdorff and RMS distance (% of the diagonal, log scale) against the share of
// the stream's bytes. The data file and the gnuplot script go to a fresh temporary folder, gnuplot
// renders there, and the PNG is moved into place atomically (a temporary name beside the target,
// then a rename), so that a failed run leaves no partial file.
#pragma once

#include <string>

#include "encoder/quality/rate_distortion.h"

namespace tetspray::quality {

// The gnuplot executable found on PATH, or "".
std::string findGnuplot();

// Throws std::runtime_error: gnuplot missing (naming the package), or its messages if it fails.
void writeRdPlot(const RateDistortion& rd, const std::string& title, const std::string& pngPath);

}  // namespace tetspray::quality
