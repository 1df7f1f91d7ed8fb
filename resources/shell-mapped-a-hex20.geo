// The curved shell sector of shell-mapped-a.geo meshed with quadratic (serendipity, 20-node)
// hexes: Gmsh puts the mid-edge nodes of the edges around the axis on the circles r = 1 ... 2,
// off the middle of the straight edges. `hexmatch --linear --quadratic` gives them back where
// they were on every edge whose corners it leaves in place (tests/test_quadratic.cpp).
Include "shell-mapped-a.geo";
Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = 1;
