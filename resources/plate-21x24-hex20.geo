// The corner plate of plate-21x24.geo meshed with quadratic (serendipity, 20-node) hexes, as an
// FE analyst's model often is: `hexmatch --linear` reads each on its corner nodes, which Gmsh
// numbers as in the linear mesh, so it reads as plate-21x24.msh does.
Include "plate-21x24.geo";
Mesh.ElementOrder = 2;
Mesh.SecondOrderIncomplete = 1;
