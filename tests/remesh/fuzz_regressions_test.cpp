// The domain files that crashed or misread the reader (data/fuzz_regressions/README.md): each is
// rejected with an InputError; any other exception fails the test. And the domains on which the
// stress suite found a crash (data/stress_regressions/README.md): each meshes to a valid mesh.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/core/validation.hpp>
#include <aftmesh/remesh/aft2d.hpp>
#include <aftmesh/remesh/domain2d.hpp>
#include <aftmesh/remesh/improve2d.hpp>

#include <filesystem>

namespace aftmesh {
namespace {

TEST(FuzzRegressions, EachDomainIsRejectedWithAnInputError) {
  const std::filesystem::path dir = std::filesystem::path(AFTMESH_REMESH_DATA) / "fuzz_regressions";
  int inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++inputs;
    EXPECT_THROW(read_domain_2d(entry.path().string()), InputError);
  }
  EXPECT_GT(inputs, 0);
}

TEST(StressRegressions, EachDomainMeshesToAValidMesh) {
  const std::filesystem::path dir =
      std::filesystem::path(AFTMESH_REMESH_DATA) / "stress_regressions";
  int inputs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".json") continue;
    SCOPED_TRACE(entry.path().filename().string());
    ++inputs;
    const Domain2 domain = read_domain_2d(entry.path().string());
    const Boundary2 boundary = discretize_boundary(domain, *domain.spacing);
    Aft2Result r = advance_front_2d(boundary.front, *domain.spacing);
    ASSERT_EQ(r.status, Aft2Result::Status::done) << r.message;
    improve_mesh_2d(r.mesh, *domain.spacing, std::move(r.neighbours));
    CheckOptions check;
    check.expected_measure = boundary.area;
    check.measure_tolerance = 1e-10;
    const MeshCheck c = check_mesh(r.mesh, check);
    EXPECT_TRUE(c.ok()) << c.summary();
  }
  EXPECT_GT(inputs, 0);
}

}  // namespace
}  // namespace aftmesh
