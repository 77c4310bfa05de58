//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode surfaceShader -n "minus";
	setAttr ".oc" -type "float3" -inf 0.2 0.1;
createNode surfaceShader -n "odd";
	setAttr ".oc" -type "float3" 0.3 nan inf;
createNode surfaceShader -n "big";
	setAttr ".oc" -type "float3" 3.4e38 -1.5e20 1e-3;
