// A curved interface: volume A, the shell sector inside shell-b.geo's, r from 1 to 2 in 6 layers,
// mapped 12 (around) x 10 (along z) on its outer face r = 2, the interface. Matched with only A
// changing, it needs exactly 17 - 12 + 13 - 10 = 8 chords inserted (tests/test_match.cpp).
SetFactory("Built-in");
nt = DefineNumber[12, Name "Parameters/quads around"];
nz = DefineNumber[10, Name "Parameters/quads along z"];
nr = DefineNumber[6, Name "Parameters/layers"];
Point(1) = {1, 0, 0};
Point(2) = {2, 0, 0};
Point(3) = {2, 0, 3};
Point(4) = {1, 0, 3};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Transfinite Curve {1, 3} = nr + 1;
Transfinite Curve {2, 4} = nz + 1;
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Surface {1};
Recombine Surface {1};
out[] = Extrude {{0, 0, 1}, {0, 0, 0}, Pi / 2} { Surface{1}; Layers{nt}; Recombine; };
Physical Volume("A", 1) = {out[1]};
Physical Surface("theta0", 2) = {1};
Physical Surface("theta90", 3) = {out[0]};
Physical Surface("bottom", 4) = {out[2]};
Physical Surface("interface", 5) = {out[3]};
Physical Surface("top", 6) = {out[4]};
Physical Surface("inner", 7) = {out[5]};
