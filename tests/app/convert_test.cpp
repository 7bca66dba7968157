// aftmesh convert: formats by extension, markers and fields kept where the output holds them,
// one warning line per thing dropped, bad input as exit 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using aftmesh::test::one_line;
using aftmesh::test::Result;
using aftmesh::test::run;
using aftmesh::test::slurp;
using aftmesh::test::temp;

// The number of lines of `s` that contain `what`.
int lines_with(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t at = s.find(what); at != std::string::npos; at = s.find(what, at + 1)) ++n;
  return n;
}

TEST(Convert, MshToMeshToMshKeepsTheFileExactly) {
  const std::string msh = temp("square.msh"), mesh = temp("square.mesh"), back = temp("back.msh");
  Result r = run("mesh " AFTMESH_CASES "/square-hole/domain.json -o " + msh + " --size 0.2");
  ASSERT_EQ(r.code, 0) << r.err;
  r = run("convert " + msh + " " + mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");  // nothing dropped
  EXPECT_NE(r.out.find("-> " + mesh), std::string::npos) << r.out;
  EXPECT_FALSE(fs::exists(temp("square.sol")));  // no fields: no .sol
  r = run("convert " + mesh + " " + back);
  ASSERT_EQ(r.code, 0) << r.err;
  // Same coordinates (bit for bit: shortest round-trip forms), cells, facets and markers.
  EXPECT_EQ(slurp(back), slurp(msh));
  EXPECT_NE(slurp(mesh).find("\nEdges\n"), std::string::npos);
}

// A one-triangle 2D .msh with a scalar, a 9-component non-symmetric (kind other) vertex field
// and a scalar cell field.
const char* const fields_msh = R"($MeshFormat
4.1 0 8
$EndMeshFormat
$Nodes
1 3 1 3
2 1 0 3
1
2
3
0 0 0
1 0 0
0 1 0
$EndNodes
$Elements
2 4 1 4
1 1 1 3
1 1 2
2 2 3
3 3 1
2 1 2 1
4 1 2 3
$EndElements
$NodeData
1
"T"
1
0
3
0
1
3
1 0.1
2 0.2
3 0.30000000000000004
$EndNodeData
$NodeData
1
"J"
1
0
3
0
9
3
1 1 2 3 4 5 6 7 8 9
2 1 2 3 4 5 6 7 8 9
3 1 2 3 4 5 6 7 8 9
$EndNodeData
$ElementData
1
"p"
1
0
3
0
1
1
4 2.5
$EndElementData
)";

TEST(Convert, FieldsGoToTheSolAndWarningsNameWhatIsDropped) {
  const std::string in = temp("in.msh"), mesh = temp("out.mesh"), back = temp("back.msh");
  std::ofstream(in) << fields_msh;
  Result r = run("convert " + in + " " + mesh);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(lines_with(r.err, "aftmesh: warning: " + mesh +
                                  ": Medit .mesh cannot hold vertex field 'J' (other, 9 "
                                  "components): dropped\n"),
            1)
      << r.err;
  EXPECT_EQ(lines_with(r.err, "aftmesh: note: " + mesh + ": Medit .mesh: fields go to the .sol"), 1)
      << r.err;
  EXPECT_EQ(lines_with(r.err, "\n"), 2) << r.err;
  const std::string sol = slurp(temp("out.sol"));
  EXPECT_NE(sol.find("SolAtVertices\n3\n1 1\n0.1\n0.2\n0.30000000000000004\n"), std::string::npos)
      << sol;
  EXPECT_NE(sol.find("SolAtTriangles\n1\n1 1\n2.5\n"), std::string::npos) << sol;
  r = run("convert " + mesh + " " + back);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const std::string msh = slurp(back);
  EXPECT_NE(
      msh.find("$NodeData\n1\n\"T\"\n1\n0\n3\n0\n1\n3\n1 0.1\n2 0.2\n3 0.30000000000000004\n"),
      std::string::npos)
      << msh;
  EXPECT_NE(msh.find("\"p\""), std::string::npos) << msh;
  EXPECT_EQ(msh.find("\"J\""), std::string::npos) << msh;

  // .vtu: no boundary facets; fields of every kind kept.
  r = run("convert " + in + " " + temp("out.vtu"));
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "aftmesh: warning: " + temp("out.vtu") +
                       ": VTK .vtu holds no boundary facets: 3 facets and their markers dropped\n");
  EXPECT_NE(slurp(temp("out.vtu")).find("Name=\"J\""), std::string::npos);
}

TEST(Convert, BadInputIsExitTwoNamingTheFile) {
  const std::string bad = temp("bad.msh");
  std::ofstream(bad) << "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Nodes\n1 3 1 3\n";
  Result r = run("convert " + bad + " " + temp("never.mesh"));
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
  EXPECT_EQ(r.err.rfind("aftmesh: error: " + bad + ":line ", 0), 0u) << r.err;
  EXPECT_FALSE(fs::exists(temp("never.mesh")));
  r = run("convert " + temp("absent.msh") + " " + temp("never.mesh"));
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "aftmesh: error: " + temp("absent.msh") + ": cannot open the file\n");
  // Unknown or read-only output formats: exit 2 before anything is read.
  r = run("convert " + bad + " " + temp("x.xyz"));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(temp("x.xyz") + ": cannot read or write '.xyz' files"), std::string::npos)
      << r.err;
  r = run("convert " + temp("in.vtu") + " " + temp("x.msh"));
  EXPECT_EQ(r.code, 2) << r.err;
  r = run("convert " + bad);
  EXPECT_EQ(r.code, 2);
  EXPECT_TRUE(one_line(r.err)) << r.err;
}

}  // namespace
