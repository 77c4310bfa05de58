//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode checker -n "a";
createNode ramp -n "b";
createNode layeredTexture -n "lt";
	setAttr -s 2 ".cs";
	setAttr ".cs[0].bm" 6;
	setAttr ".cs[0].a" 0.5;
	setAttr ".cs[1].bm" 0;
connectAttr "a.oc" "lt.cs[0].c";
connectAttr "b.oc" "lt.cs[1].c";
createNode surfaceShader -n "l";
connectAttr "lt.oc" "l.oc";
