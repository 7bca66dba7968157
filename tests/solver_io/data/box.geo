// Source of box_gmsh41_binary.msh, written by Gmsh 4.8.4 (Debian 12):
//   gmsh box.geo -3 -format msh41 -bin -o box_gmsh41_binary.msh
// The unit cube, bottom face marked 1, the other faces 2, edge lines and corner points too.
SetFactory("OpenCASCADE");
Box(1) = {0, 0, 0, 1, 1, 1};
Mesh.MeshSizeMin = 0.7;
Mesh.MeshSizeMax = 0.7;
Physical Surface("bottom", 1) = {5};
Physical Surface("sides", 2) = {1, 2, 3, 4, 6};
Physical Volume("solid", 9) = {1};
Physical Curve("edges", 4) = {1, 2, 3};
Physical Point("corners", 7) = {1, 2};
