MeshVersionFormatted 2
Dimension 3
SolAtVertices
4
1 3
1 0 1 0 0 1
2 0 2 0 0 2
3 0 3 0 0 3
4 0 4 0 0 4
SolAtTetrahedra 1 1 2
1 0 0
End
