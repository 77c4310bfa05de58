//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode lambert -n "a";
	setAttr ".c" -type "float3" 1 0