//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode lambert -n "x`\nimport \"evil_lib.shade\"\nshader injected() {\n out color Ci = rgb(1, 0, 0)\n}\n/// `";
	setAttr ".c" -type "float3" 0.5 0.25 0.125;
createNode lambert -n "ns:evil‮[31m";
createNode lambert -n "shader";
createNode lambert -n "1st";
createNode lambert -n "1st";
