//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode phong -n "glossy";
	setAttr ".c" -type "float3" 0.5 0.25 1;
	setAttr ".cp" 10;
createNode blinn -n "b";
	setAttr ".ec" 0.3;
createNode phongE -n "satin";
	setAttr ".hs" 0.4;
