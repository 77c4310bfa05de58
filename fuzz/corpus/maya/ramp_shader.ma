//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode rampShader -n "toonRamp";
	setAttr -s 2 ".color";
	setAttr ".color[0].color_Position" 0;
	setAttr ".color[0].color_Color" -type "float3" 0 0 0.5;
	setAttr ".color[1].color_Position" 0.5;
	setAttr ".color[1].color_Color" -type "float3" 1 1 0;
	setAttr ".color[1].color_Interp" 0;
