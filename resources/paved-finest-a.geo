// paved-a.geo with much smaller quads (element size 0.25, against 0.7: 1,838 quads on the face),
// the finest paved face of the robustness tests of matching (tests/test_match.cpp). Otherwise as
// paved-a.geo:
// Paper Section 5.1, volume A: a block swept from a *paved* (unstructured all-quad) source face.
// The source face z = 4 is the interface with volume B (mapped-b.geo).
// Gmsh 4.8: Frontal-Delaunay (6) with Blossom recombination gives all-quad paved faces; the
// Frontal-Delaunay-for-quads algorithm (8) crashes on a plain square.
SetFactory("Built-in");
size = DefineNumber[0.25, Name "Parameters/element size"];
layers = DefineNumber[8, Name "Parameters/sweep layers"];
Point(1) = {0, 0, 4, size};
Point(2) = {10, 0, 4, size};
Point(3) = {10, 10, 4, size};
Point(4) = {0, 10, 4, size};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Mesh.Algorithm = 6;
Mesh.RecombinationAlgorithm = 1;
Recombine Surface {1};
out[] = Extrude {0, 0, -4} { Surface{1}; Layers{layers}; Recombine; };
Physical Volume("A", 1) = {out[1]};
Physical Surface("interface", 1) = {1};
Physical Surface("bottom", 2) = {out[0]};
Physical Surface("side_y0", 3) = {out[2]};
Physical Surface("side_x10", 4) = {out[3]};
Physical Surface("side_y10", 5) = {out[4]};
Physical Surface("side_x0", 6) = {out[5]};
