//Maya ASCII 2024 scene
requires maya "2024";
currentUnit -l centimeter -a degree -t film;
createNode lambert -n "m";
createNode shadingEngine -n "mSG";
	setAttr ".ihi" 0;
	setAttr ".ro" yes;
connectAttr "m.oc" "mSG.ss";
select -ne :initialShadingGroup;
	setAttr -s 2 ".dsm";
select -ne :lambert1;
	setAttr ".c" -type "float3" 0.4 0.4 0.4;
