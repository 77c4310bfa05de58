//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode surfaceLuminance -n "lum";
createNode ramp -n "toon";
	setAttr ".in" 0;
	setAttr -s 3 ".cel";
	setAttr ".cel[0:2].ep" 0 0.35 0.7;
	setAttr ".cel[0:2].ec" -type "float3" 0.08 0.1 0.25 0.45 0.3 0.55 0.95 0.8 0.55;
connectAttr "lum.ov" "toon.uv.v";
createNode surfaceShader -n "s";
connectAttr "toon.oc" "s.oc";
