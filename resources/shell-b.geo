// A curved interface (issue #4's acceptance): volume B, a sector of a thick cylindrical shell,
// r from 2 to 3, theta from 0 to 90 degrees, z from 0 to 3, mapped 17 (around) x 13 (along z) on
// its inner face r = 2, which is the interface with shell-mapped-a.geo and shell-paved-a.geo.
// The sector is a rectangle of the x-z plane turned about the z axis.
SetFactory("Built-in");
nt = DefineNumber[17, Name "Parameters/quads around"];
nz = DefineNumber[13, Name "Parameters/quads along z"];
nr = DefineNumber[4, Name "Parameters/layers"];
Point(1) = {2, 0, 0};
Point(2) = {3, 0, 0};
Point(3) = {3, 0, 3};
Point(4) = {2, 0, 3};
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
Physical Volume("B", 2) = {out[1]};
Physical Surface("theta0", 2) = {1};
Physical Surface("theta90", 3) = {out[0]};
Physical Surface("bottom", 4) = {out[2]};
Physical Surface("outer", 5) = {out[3]};
Physical Surface("top", 6) = {out[4]};
Physical Surface("interface", 7) = {out[5]};
