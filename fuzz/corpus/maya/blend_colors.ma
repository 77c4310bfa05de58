//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode blendColors -n "blendN";
	setAttr ".c1" -type "float3" 1 0 0;
	setAttr ".c2" -type "float3" 0 0 1;
	setAttr ".b" 0.25;
createNode surfaceShader -n "blend";
connectAttr "blendN.op" "blend.oc";
