//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode lambert -n "matte";
	setAttr ".c" -type "float3" 0.5 0.25 1;
	setAttr ".dc" 0.8;
	setAttr ".ic" -type "float3" 0.1 0 0;
