// Every case of cases/ (each folder with a domain.json, found when the tests run) meshed by the
// tool as a user runs it: `aftmesh mesh` succeeds, `aftmesh quality` finds the mesh valid
// (positive cells, conforming, boundary, area), with the boundary the generator reported and a
// floor on the smallest angle (17.3.15); and twice over, giving the same bytes. The same for
// the 3D cases (each folder with a surface.mesh: a closed surface that `aftmesh mesh` fills
// with tetrahedra, #8).
#include <gtest/gtest.h>
#include <unistd.h>

#include <sys/wait.h>
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;

// The cases the documentation shows (docs/cases.md): deleting one must fail a test.
const std::vector<std::string> kExpected = {
    "disk",   "fig17-10-point-source", "fig17-5-circle", "fig17-9-background", "naca0012",
    "square", "square-hole",           "three-holes"};

// The smallest angle every case keeps, in degrees; none for the stretched case, whose
// Euclidean angles are small by design.
constexpr double kMinAngleFloor = 20;
const std::set<std::string> kStretched = {"fig17-9-background"};

const std::vector<std::string> kExpected3d = {"ball", "cube", "cube-cavity", "wing-box"};
const std::vector<std::string> kExpectedGeometry = {
    "geo-cone",  "geo-cube", "geo-cube-cylinder-hole", "geo-cylinder", "geo-sphere",
    "geo-torus", "geo-wing"};

// The folders of cases/ that hold `file`.
std::vector<std::string> case_names(const char* file = "domain.json") {
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(AFTMESH_CASES))
    if (fs::exists(e.path() / file)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

struct Result {
  int code;
  std::string out, err;
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

class Case : public ::testing::TestWithParam<std::string> {
 protected:
  // A folder of this test's own, unique to the process: ctest runs tests in parallel.
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("aftmesh_case_" + GetParam() + "_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) const {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string command = std::string(AFTMESH_EXECUTABLE) + " " + args + " >" + out.string() +
                                " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

  fs::path dir_;
};

TEST_P(Case, MeshesToAValidMesh) {
  const std::string domain = std::string(AFTMESH_CASES) + "/" + GetParam() + "/domain.json";
  const std::string mesh = (dir_ / "mesh.mesh").string();
  Result r = run("mesh " + domain + " -o " + mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  // "<domain>: N vertices, N triangles, N boundary sides -> <mesh>" (no std::regex: GCC 12
  // warns inside it under the sanitizers).
  unsigned long vertices = 0, triangles = 0, sides = 0;
  const std::size_t counts = r.out.rfind(": ", r.out.find(" vertices, "));
  ASSERT_NE(counts, std::string::npos) << r.out;
  ASSERT_EQ(
      std::sscanf(r.out.c_str() + counts + 2, "%lu vertices, %lu triangles, %lu boundary sides",
                  &vertices, &triangles, &sides),
      3)
      << r.out;
  EXPECT_GT(vertices, 0u);
  EXPECT_GT(triangles, 0u);
  EXPECT_GT(sides, 0u);

  // The JSON report, the stable form for programs (keys in any order).
  r = run("quality --json - " + mesh);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_TRUE(report.at("valid").get<bool>()) << r.out;
  // The file holds what the generator made: the same cells and boundary sides.
  EXPECT_EQ(report.at("cells").get<unsigned long>(), triangles);
  EXPECT_EQ(report.at("boundary_facets").get<unsigned long>(), sides);
  const double min_angle = report.at("angles").at("min").get<double>();
  EXPECT_GT(min_angle, 0);
  if (!kStretched.count(GetParam())) {
    EXPECT_GT(min_angle, kMinAngleFloor) << r.out;
  }
}

// Determinism (#11): the same domain and options give byte-identical files, run after run, in
// the native HDF5 format (with its XDMF) and in Gmsh's.
TEST_P(Case, SameInputSameBytes) {
  const std::string domain = std::string(AFTMESH_CASES) + "/" + GetParam() + "/domain.json";
  for (const char* run_dir : {"a", "b"}) {
    fs::create_directories(dir_ / run_dir);
    for (const char* file : {"mesh.h5", "mesh.msh"}) {
      const Result r = run("mesh " + domain + " -o " + (dir_ / run_dir / file).string());
      ASSERT_EQ(r.code, 0) << r.err;
    }
  }
  for (const char* file : {"mesh.h5", "mesh.xdmf", "mesh_facets.xdmf", "mesh.msh"}) {
    const std::string a = slurp(dir_ / "a" / file), b = slurp(dir_ / "b" / file);
    EXPECT_FALSE(a.empty()) << file;
    EXPECT_TRUE(a == b) << file << " differs between two runs";
  }
}

// Test names: letters, digits and underscores only.
std::string test_name(const ::testing::TestParamInfo<std::string>& param) {
  std::string name = param.param;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Cases, Case, ::testing::ValuesIn(case_names()), test_name);

TEST(Cases, TheDocumentedCasesArePresent) {
  const std::vector<std::string> names = case_names();
  for (const std::string& expected : kExpected)
    EXPECT_TRUE(std::binary_search(names.begin(), names.end(), expected))
        << "cases/" << expected << "/domain.json is missing";
  const std::vector<std::string> names3d = case_names("surface.mesh");
  for (const std::string& expected : kExpected3d)
    EXPECT_TRUE(std::binary_search(names3d.begin(), names3d.end(), expected))
        << "cases/" << expected << "/surface.mesh is missing";
  const std::vector<std::string> geometries = case_names("geometry.json");
  for (const std::string& expected : kExpectedGeometry)
    EXPECT_TRUE(std::binary_search(geometries.begin(), geometries.end(), expected))
        << "cases/" << expected << "/geometry.json is missing";
}

// The 3D cases, at the sizes that grow inward from their surfaces (the default).
using SurfaceCase = Case;

TEST_P(SurfaceCase, MeshesToAValidMesh) {
  const std::string surface = std::string(AFTMESH_CASES) + "/" + GetParam() + "/surface.mesh";
  const std::string mesh = (dir_ / "mesh.mesh").string();
  Result r = run("mesh " + surface + " -o " + mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  unsigned long vertices = 0, tetrahedra = 0, faces = 0;
  const std::size_t counts = r.out.rfind(": ", r.out.find(" vertices, "));
  ASSERT_NE(counts, std::string::npos) << r.out;
  ASSERT_EQ(
      std::sscanf(r.out.c_str() + counts + 2, "%lu vertices, %lu tetrahedra, %lu boundary faces",
                  &vertices, &tetrahedra, &faces),
      3)
      << r.out;
  EXPECT_GT(tetrahedra, faces / 2);
  r = run("quality --json - " + mesh);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_TRUE(report.at("valid").get<bool>()) << r.out;
  EXPECT_EQ(report.at("dimension").get<int>(), 3);
  EXPECT_EQ(report.at("cells").get<unsigned long>(), tetrahedra);
  EXPECT_EQ(report.at("boundary_facets").get<unsigned long>(), faces);
  EXPECT_GT(report.at("dihedral_angles").at("min").get<double>(), 0);
}

TEST_P(SurfaceCase, SameInputSameBytes) {
  const std::string surface = std::string(AFTMESH_CASES) + "/" + GetParam() + "/surface.mesh";
  for (const char* run_dir : {"a", "b"}) {
    fs::create_directories(dir_ / run_dir);
    const Result r = run("mesh " + surface + " -o " + (dir_ / run_dir / "mesh.msh").string());
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const std::string a = slurp(dir_ / "a" / "mesh.msh"), b = slurp(dir_ / "b" / "mesh.msh");
  EXPECT_FALSE(a.empty());
  EXPECT_TRUE(a == b) << "mesh.msh differs between two runs";
}

INSTANTIATE_TEST_SUITE_P(Cases3d, SurfaceCase, ::testing::ValuesIn(case_names("surface.mesh")),
                         test_name);

// The 3D geometry cases (#9, each folder with a geometry.json): the surface alone, with at
// least 95% of its edges of metric length in [1/sqrt2, sqrt2] (the tool's own report), drawn;
// then the volume mesh, valid, on that same surface.
using GeometryCase = Case;

TEST_P(GeometryCase, SurfaceInBandAndAValidVolume) {
  const std::string geometry = std::string(AFTMESH_CASES) + "/" + GetParam() + "/geometry.json";
  const std::string surface = (dir_ / "surface.mesh").string(),
                    mesh = (dir_ / "mesh.mesh").string();
  Result r = run("mesh " + geometry + " --surface-only -o " + surface);
  ASSERT_EQ(r.code, 0) << r.err;
  // "<file>: N patches, N surface vertices, N triangles; P% of the N edges of metric length..."
  unsigned long patches = 0, vertices = 0, triangles = 0, edges = 0;
  double percent = 0;
  const std::size_t at = r.out.rfind(": ", r.out.find(" patches, "));
  ASSERT_NE(at, std::string::npos) << r.out;
  ASSERT_EQ(std::sscanf(r.out.c_str() + at + 2,
                        "%lu patches, %lu surface vertices, %lu triangles; %lf%% of the %lu edges",
                        &patches, &vertices, &triangles, &percent, &edges),
            5)
      << r.out;
  EXPECT_GE(percent, 95.0) << r.out;
  EXPECT_EQ(2 * edges, 3 * triangles);  // closed: every edge of two triangles
  r = run("plot " + surface + " -o " + (dir_ / "surface.png").string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_GT(fs::file_size(dir_ / "surface.png"), 1000u);

  r = run("mesh " + geometry + " -o " + mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("quality --json - " + mesh);
  ASSERT_EQ(r.code, 0) << r.out << r.err;
  const nlohmann::json report = nlohmann::json::parse(r.out);
  EXPECT_TRUE(report.at("valid").get<bool>()) << r.out;
  EXPECT_EQ(report.at("boundary_facets").get<unsigned long>(), triangles);
  EXPECT_GT(report.at("dihedral_angles").at("min").get<double>(), 10);
}

INSTANTIATE_TEST_SUITE_P(Geometry3d, GeometryCase, ::testing::ValuesIn(case_names("geometry.json")),
                         test_name);

}  // namespace
