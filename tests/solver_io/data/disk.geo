// Source of disk_gmsh41_binary.msh, written by Gmsh 4.8.4 (Debian 12):
//   gmsh disk.geo -2 -format msh41 -bin -o disk_gmsh41_binary.msh
// A rectangle with a circular hole (circle arcs around a centre point), named physical groups.
lc = 0.35;
Point(1) = {0, 0, 0, lc}; Point(2) = {2, 0, 0, lc}; Point(3) = {2, 1, 0, lc};
Point(4) = {0, 1, 0, lc}; Point(5) = {0.5, 0.5, 0, lc}; Point(6) = {0.7, 0.5, 0, lc};
Point(7) = {0.3, 0.5, 0, lc};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Circle(5) = {6, 5, 7}; Circle(6) = {7, 5, 6};
Curve Loop(1) = {1, 2, 3, 4}; Curve Loop(2) = {5, 6};
Plane Surface(1) = {1, 2};
Physical Curve("wall", 3) = {1, 3};
Physical Curve("inlet", 4) = {4};
Physical Curve("outlet", 5) = {2};
Physical Curve("hole", 6) = {5, 6};
Physical Surface("fluid", 11) = {1};
Physical Point("corner", 20) = {1};
