//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode clamp -n "cl";
	setAttr ".mn" -type "float3" 0.2 0.2 0.2;
	setAttr ".mx" -type "float3" 0.8 0.8 0.8;
	setAttr ".ip" -type "float3" 0.1 0.5 0.9;
createNode setRange -n "r";
	setAttr ".v" -type "float3" 0.5 0.25 2;
	setAttr ".om" -type "float3" 1 1 1;
	setAttr ".m" -type "float3" 10 10 10;
connectAttr "cl.op" "r.v";
createNode surfaceShader -n "range";
connectAttr "r.ov" "range.oc";
