//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode layeredShader -n "stack";
	setAttr ".cs[0].c" -type "float3" 1 0 0;
	setAttr ".cs[0].t" -type "float3" 0.25 0.25 0.25;
	setAttr ".cs[1].c" -type "float3" 0 0 1;
