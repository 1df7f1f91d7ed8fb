// mapped-b.geo with 30 x 30 quads on its face (against 15 x 15), for the robustness tests of
// matching (tests/test_match.cpp). Otherwise as mapped-b.geo:
// Paper Section 5.1, volume B: a mapped block on top of paved-a.geo; its face z = 4 is mapped
// (structured) where A's is paved. Sweeping forces it to be a linking surface in the paper.
SetFactory("Built-in");
n = DefineNumber[30, Name "Parameters/quads per side"];
layers = DefineNumber[8, Name "Parameters/layers"];
Point(1) = {0, 0, 4};
Point(2) = {10, 0, 4};
Point(3) = {10, 10, 4};
Point(4) = {0, 10, 4};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Transfinite Curve {1, 2, 3, 4} = n + 1;
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Surface {1};
Recombine Surface {1};
out[] = Extrude {0, 0, 4} { Surface{1}; Layers{layers}; Recombine; };
Physical Volume("B", 2) = {out[1]};
Physical Surface("interface", 1) = {1};
Physical Surface("top", 2) = {out[0]};
Physical Surface("side_y0", 3) = {out[2]};
Physical Surface("side_x10", 4) = {out[3]};
Physical Surface("side_y10", 5) = {out[4]};
Physical Surface("side_x0", 6) = {out[5]};
