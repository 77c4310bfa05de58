//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode plusMinusAverage -n "p";
	setAttr ".i3[0]" -type "float3" 1 2 3;
	setAttr ".i3[2]" -type "float3" 3 4 5;
	setAttr ".op" 3;
createNode surfaceShader -n "average";
connectAttr "p.o3" "average.oc";
