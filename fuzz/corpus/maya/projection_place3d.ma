//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode place3dTexture -n "p3";
	setAttr ".t" -type "double3" 1 2 3;
createNode checker -n "ch";
createNode projection -n "pr";
	setAttr ".pt" 1;
connectAttr "ch.oc" "pr.im";
connectAttr "p3.wim" "pr.pm";
createNode surfaceShader -n "proj";
connectAttr "pr.oc" "proj.oc";
