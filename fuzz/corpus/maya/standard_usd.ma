//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode standardSurface -n "std";
	setAttr ".b" 1;
	setAttr ".bc" -type "float3" 0.2 0.4 0.6;
	setAttr ".e" 0.5;
	setAttr ".ec" -type "float3" 1 0 0;
createNode usdPreviewSurface -n "usd";
	setAttr ".diffuseColor" -type "float3" 0.5 0.5 0.5;
	setAttr ".emissiveColor" -type "float3" 0 0.1 0;
