// The random closed surfaces of tests/support/random_surfaces.hpp, the input of the 3D
// generator's stress check (#8, #11): seeds 0..199 are valid inputs of check_closed_surface as
// given (no face or shell turned), with the shells, markers and volume the generator states;
// cavities keep their distance; a seed gives the same surface on every call.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/surface3d.hpp>

#include "random_surfaces.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>

namespace aftmesh {
namespace {

using test::RandomSurface;

constexpr int seeds = 200;
constexpr int seeds_per_shard = 25;  // 8 shards: ctest runs them side by side

// Seeds [first, first + 25): check_closed_surface accepts each surface as given.
class RandomSurfaceSeeds : public testing::TestWithParam<int> {};

TEST_P(RandomSurfaceSeeds, AreValidClosedSurfacesAsGiven) {
  for (int seed = GetParam(); seed < GetParam() + seeds_per_shard; ++seed) {
    const RandomSurface r = test::random_closed_surface(seed);
    SCOPED_TRACE(r.description);
    const Mesh3& m = r.surface;
    SurfaceCheckReport report;
    ClosedSurface s;
    try {
      s = check_closed_surface(m, r.description, &report);
    } catch (const InputError& e) {
      ADD_FAILURE() << e.message();
      continue;
    }
    EXPECT_EQ(report.flipped_faces, 0u);
    EXPECT_EQ(report.flipped_shells, 0u);
    EXPECT_TRUE(report.warnings.empty());
    EXPECT_EQ(s.shells, r.shells);
    EXPECT_GT(r.volume, 0);
    EXPECT_NEAR(s.volume, r.volume, 1e-12 * r.volume);
    // Faces as given, and marker = shell + 1 (the cavities in the order of their faces).
    ASSERT_EQ(s.faces.size(), std::size_t(m.num_facets()));
    for (Id f = 0; f < m.num_facets(); ++f) {
      ASSERT_EQ(s.faces[f][0], m.facet(f)[0]) << f;
      ASSERT_EQ(s.faces[f][1], m.facet(f)[1]) << f;
      ASSERT_EQ(s.faces[f][2], m.facet(f)[2]) << f;
      ASSERT_EQ(s.shell[f] + 1, m.facet_marker[f]) << f;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds0To199, RandomSurfaceSeeds,
                         testing::Range(0, seeds, seeds_per_shard));

// Sizes and the mix: 100..5000 faces, facets only, boxes with 0, 1, 2 and 3 cavities, of
// both kinds.
TEST(RandomSurfaces, SizesAndKindsCoverTheRange) {
  std::map<int, int> boxes_by_shells;
  std::size_t fewest = SIZE_MAX, most = 0, total = 0;
  for (int seed = 0; seed < seeds; ++seed) {
    const RandomSurface r = test::random_closed_surface(seed);
    SCOPED_TRACE(r.description);
    const Mesh3& m = r.surface;
    EXPECT_EQ(m.num_cells(), 0u);
    EXPECT_GE(m.num_facets(), 100u);
    EXPECT_LE(m.num_facets(), 5000u);
    EXPECT_EQ(m.facet_marker.size(), std::size_t(m.num_facets()));
    fewest = std::min<std::size_t>(fewest, m.num_facets());
    most = std::max<std::size_t>(most, m.num_facets());
    total += m.num_facets();
    EXPECT_GT(r.spacing, 0);
    EXPECT_EQ(r.description.find(seed % 2 == 0 ? "star polyhedron" : "box "), 0u);
    EXPECT_NE(r.description.find("seed " + std::to_string(seed)), std::string::npos);
    if (seed % 2 == 1)
      ++boxes_by_shells[r.shells];
    else
      EXPECT_EQ(r.shells, 1);
  }
  for (int shells = 1; shells <= 4; ++shells)
    EXPECT_GT(boxes_by_shells[shells], 0) << "no box with " << shells - 1 << " cavities";
  std::printf(
      "random surfaces 0..%d: %zu..%zu faces, %zu in all; boxes with 0/1/2/3 "
      "cavities: %d/%d/%d/%d\n",
      seeds - 1, fewest, most, total, boxes_by_shells[1], boxes_by_shells[2], boxes_by_shells[3],
      boxes_by_shells[4]);
}

TEST(RandomSurfaces, CavitiesKeepTwoSpacingsFromEachOtherAndTheBox) {
  bool balls = false, cubes = false;
  for (int seed = 1; seed < seeds; seed += 2) {
    const RandomSurface r = test::random_box_with_cavities(seed);
    SCOPED_TRACE(r.description);
    balls = balls || r.description.find("ball") != std::string::npos;
    cubes = cubes || r.description.find("box)") != std::string::npos ||
            r.description.find("box,") != std::string::npos;
    const Mesh3& m = r.surface;
    std::vector<std::array<double, 6>> box(
        std::size_t(r.shells), {INFINITY, INFINITY, INFINITY, -INFINITY, -INFINITY, -INFINITY});
    for (Id f = 0; f < m.num_facets(); ++f)
      for (Id v : m.facet(f))
        for (int c = 0; c < 3; ++c) {
          auto& b = box[m.facet_marker[f] - 1];
          b[c] = std::min(b[c], m.point_data(v)[c]);
          b[3 + c] = std::max(b[3 + c], m.point_data(v)[c]);
        }
    const double gap = 2 * r.spacing;
    for (int i = 1; i < r.shells; ++i) {
      for (int c = 0; c < 3; ++c) {
        EXPECT_GE(box[i][c] - box[0][c], gap) << "cavity " << i;
        EXPECT_GE(box[0][3 + c] - box[i][3 + c], gap) << "cavity " << i;
      }
      for (int j = 1; j < i; ++j) {
        bool apart = false;
        for (int c = 0; c < 3; ++c)
          apart = apart || box[i][c] - box[j][3 + c] >= gap || box[j][c] - box[i][3 + c] >= gap;
        EXPECT_TRUE(apart) << "cavities " << j << " and " << i;
      }
    }
  }
  EXPECT_TRUE(balls);
  EXPECT_TRUE(cubes);
}

// The geodesic sphere under both kinds of surface: 10 n^2 + 2 unit directions, 20 n^2 faces
// facing outward (each seen positively from the centre), every edge in two faces.
TEST(RandomSurfaces, GeodesicSpheresAreClosedAndFaceOutward) {
  for (int n = 1; n <= 12; ++n) {
    const test::random_surfaces_detail::Geodesic g =
        test::random_surfaces_detail::geodesic_sphere(n);
    ASSERT_EQ(g.dirs.size(), std::size_t(10 * n * n + 2)) << n;
    ASSERT_EQ(g.faces.size(), std::size_t(20 * n * n)) << n;
    for (const auto& d : g.dirs) EXPECT_NEAR(d[0] * d[0] + d[1] * d[1] + d[2] * d[2], 1, 1e-15);
    std::map<std::pair<Id, Id>, int> edges;
    for (const auto& f : g.faces) {
      EXPECT_GT(test::random_surfaces_detail::det3(g.dirs[f[0]], g.dirs[f[1]], g.dirs[f[2]]), 0);
      for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
    }
    for (const auto& [e, count] : edges) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(edges.count({e.second, e.first}), 1u);
    }
  }
}

bool same(const RandomSurface& a, const RandomSurface& b) {
  return a.surface.coords == b.surface.coords && a.surface.facet2vert == b.surface.facet2vert &&
         a.surface.facet_marker == b.surface.facet_marker && a.volume == b.volume &&
         a.spacing == b.spacing && a.shells == b.shells && a.description == b.description;
}

// FNV-1a over the coordinates' bytes and the faces.
std::uint64_t fingerprint(const Mesh3& m) {
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto add = [&h](const void* data, std::size_t n) {
    const auto* p = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ p[i]) * 0x100000001b3ULL;
  };
  add(m.coords.data(), m.coords.size() * sizeof(double));
  add(m.facet2vert.data(), m.facet2vert.size() * sizeof(Id));
  add(m.facet_marker.data(), m.facet_marker.size() * sizeof(int));
  return h;
}

TEST(RandomSurfaces, ASeedGivesTheSameSurfaceAndSeedsDiffer) {
  for (std::uint64_t seed : {0, 1, 2, 3, 58, 117, 198, 199}) {
    EXPECT_TRUE(same(test::random_closed_surface(seed), test::random_closed_surface(seed))) << seed;
    EXPECT_TRUE(same(test::random_star_polyhedron(seed), test::random_star_polyhedron(seed)))
        << seed;
    EXPECT_TRUE(same(test::random_box_with_cavities(seed), test::random_box_with_cavities(seed)))
        << seed;
  }
  std::set<std::vector<double>> stars, boxes;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    stars.insert(test::random_star_polyhedron(seed).surface.coords);
    boxes.insert(test::random_box_with_cavities(seed).surface.coords);
  }
  EXPECT_EQ(stars.size(), 40u);
  EXPECT_EQ(boxes.size(), 40u);
  // random_closed_surface picks by seed: even a star, odd a box.
  EXPECT_TRUE(same(test::random_closed_surface(10), test::random_star_polyhedron(10)));
  EXPECT_TRUE(same(test::random_closed_surface(11), test::random_box_with_cavities(11)));
}

// The same surfaces on every standard library and compiler (the generator draws from
// std::mt19937_64 with its own conversions and uses only +, -, *, / and sqrt): fingerprints of
// the coordinates' bits and the faces as generated here. A deliberate change of the generator
// changes them: print the new ones (the failure message shows them) and update this list.
TEST(RandomSurfaces, FingerprintsAreStable) {
  const std::pair<std::uint64_t, std::uint64_t> expected[] = {{0, 0x27fad1c6a79f695eULL},
                                                              {1, 0x5085ba0c1f4d5539ULL},
                                                              {2, 0x58e5e7eba754ac1fULL},
                                                              {3, 0x2f4523be10b100f1ULL},
                                                              {67, 0xef6c6eb6457119b7ULL}};
  for (const auto& [seed, hash] : expected) {
    const RandomSurface r = test::random_closed_surface(seed);
    EXPECT_EQ(fingerprint(r.surface), hash)
        << "seed " << seed << ": " << r.description << ", fingerprint 0x" << std::hex
        << fingerprint(r.surface);
  }
}

}  // namespace
}  // namespace aftmesh
