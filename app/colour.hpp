#pragma once
// Colours shared by the pictures.
#include <algorithm>

namespace aftmesh::cli {

struct Rgb {
  double r, g, b;
};

// A perceptually ordered map of t in [0, 1] (stops taken from matplotlib's viridis).
inline Rgb viridis(double t) {
  static constexpr Rgb stops[] = {{0.267, 0.005, 0.329},
                                  {0.230, 0.322, 0.546},
                                  {0.128, 0.567, 0.551},
                                  {0.369, 0.789, 0.383},
                                  {0.993, 0.906, 0.144}};
  const double s = std::clamp(t, 0.0, 1.0) * 4;
  const int i = std::min(3, static_cast<int>(s));
  const double f = s - i;
  return {stops[i].r + f * (stops[i + 1].r - stops[i].r),
          stops[i].g + f * (stops[i + 1].g - stops[i].g),
          stops[i].b + f * (stops[i + 1].b - stops[i].b)};
}

}  // namespace aftmesh::cli
