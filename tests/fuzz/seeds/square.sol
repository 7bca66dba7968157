MeshVersionFormatted 2
Dimension 2
SolAtVertices
4
2 1 3
1 1 0 1
2 2 0 2
3 3 0.5 3
4 4 0 4
SolAtTriangles
2
1 2
0.5 1
-1 2
End
# aftmesh field names: <section> <index> <name>
# SolAtVertices 1 h
# SolAtTriangles 1 u
