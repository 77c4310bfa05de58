//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode multiplyDivide -n "d";
	setAttr ".i1" -type "float3" 1 2 3;
	setAttr ".i2" -type "float3" 2 4 0.5;
	setAttr ".op" 2;
createNode surfaceShader -n "divide";
connectAttr "d.o" "divide.oc";
