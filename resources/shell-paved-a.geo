// A curved *paved* interface: volume A, its face the cylinder patch r = 2 (theta 0 to 90 degrees,
// z 0 to 3, as shell-b.geo's inner face) meshed unstructured with quads of about 0.5, then
// extruded along the face's normal, inwards, 0.6 deep in 8 layers. Its 62 quads lie up to 0.025
// from shell-b.geo's nodes, the sag of flat quads on a curve: more than the 0.1 h that matching
// takes for beta on flat surfaces, so it allows for the sags (tests/test_match.cpp).
// Gmsh 4.8: Frontal-Delaunay (6) with Blossom recombination; the Frontal-Delaunay-for-quads
// algorithm (8) crashes on this patch.
SetFactory("Built-in");
size = DefineNumber[0.5, Name "Parameters/element size"];
layers = DefineNumber[8, Name "Parameters/layers"];
Point(1) = {0, 0, 0, size};
Point(2) = {2, 0, 0, size};
Point(3) = {0, 2, 0, size};
Circle(1) = {2, 1, 3};
patch[] = Extrude {0, 0, 3} { Curve{1}; };
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 1;
Recombine Surface {patch[1]};
out[] = Extrude { Surface{patch[1]}; Layers{ {layers}, {-0.6} }; Recombine; };
Physical Volume("A", 1) = {out[1]};
Physical Surface("interface", 5) = {patch[1]};
Physical Surface("inner", 7) = {out[0]};
Physical Surface("bottom", 2) = {out[2]};
Physical Surface("theta90", 3) = {out[3]};
Physical Surface("top", 4) = {out[4]};
Physical Surface("theta0", 6) = {out[5]};
