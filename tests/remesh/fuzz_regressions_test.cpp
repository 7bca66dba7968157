// The domain files that crashed or misread the reader (data/fuzz_regressions/README.md): each is
// rejected with an InputError; any other exception fails the test.
#include <gtest/gtest.h>
#include <aftmesh/core/error.hpp>
#include <aftmesh/remesh/domain2d.hpp>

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

}  // namespace
}  // namespace aftmesh
