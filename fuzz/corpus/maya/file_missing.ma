//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode place2dTexture -n "p";
createNode file -n "grid";
	setAttr ".ftn" -type "string" "textures/grid.png";
	setAttr ".cs" -type "string" "sRGB";
connectAttr "p.o" "grid.uv";
createNode lambert -n "m";
connectAttr "grid.oc" "m.c";
