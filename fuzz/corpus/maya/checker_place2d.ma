//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode place2dTexture -n "p";
	setAttr ".re" -type "float2" 2 3;
	setAttr ".ro" 45;
	setAttr ".mu" yes;
createNode checker -n "ch";
	setAttr ".c1" -type "float3" 1 1 1;
	setAttr ".c2" -type "float3" 0 0 0;
connectAttr "p.o" "ch.uv";
connectAttr "p.ofs" "ch.fs";
createNode surfaceShader -n "board";
connectAttr "ch.oc" "board.oc";
