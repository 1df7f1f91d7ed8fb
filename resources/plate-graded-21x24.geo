// plate-21x24.geo with graded spacing: along x the quads grow by 1.08 from one to the next (from
// 0.42 to 1.94 wide), along y they are finer at both ends (a bump of 0.3). Against the uniform
// 29 x 30 stiffener (stiffener-29x30.geo) its chords lie farther from the partners the order of
// the chords gives them than the relaxed pairing allows (tests/test_match.cpp).
SetFactory("Built-in");
nx = DefineNumber[21, Name "Parameters/quads along x"];
ny = DefineNumber[24, Name "Parameters/quads along y"];
layers = DefineNumber[4, Name "Parameters/layers"];
Point(1) = {0, 0, 0};
Point(2) = {21, 0, 0};
Point(3) = {21, 24, 0};
Point(4) = {0, 24, 0};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Transfinite Curve {1} = nx + 1 Using Progression 1.08;
Transfinite Curve {3} = nx + 1 Using Progression 1 / 1.08;
Transfinite Curve {2, 4} = ny + 1 Using Bump 0.3;
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Transfinite Surface {1};
Recombine Surface {1};
out[] = Extrude {0, 0, -4} { Surface{1}; Layers{layers}; Recombine; };
Physical Volume("plate", 1) = {out[1]};
Physical Surface("interface", 1) = {1};
Physical Surface("bottom", 2) = {out[0]};
Physical Surface("side_y0", 3) = {out[2]};
Physical Surface("side_x21", 4) = {out[3]};
Physical Surface("side_y24", 5) = {out[4]};
Physical Surface("side_x0", 6) = {out[5]};
